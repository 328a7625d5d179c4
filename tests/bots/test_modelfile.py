"""Model files read through bots/modelfile.py: each read a copy of its own, a changed file read again."""

import numpy as np

from arena.bots import modelfile


def test_a_model_file_read_again_gives_copies_and_a_rewritten_one_its_new_entries(tmp_path):
    path = tmp_path / "model.npz"
    modelfile.write(path, "test-model", 1, {"w": np.arange(3.0)})
    first = modelfile.read(path, "test-model", 1)
    first["w"][0] = 99.0  # an agent learning on its copy
    assert modelfile.read(path, "test-model", 1)["w"].tolist() == [0.0, 1.0, 2.0]
    modelfile.write(path, "test-model", 1, {"w": np.arange(5.0)})  # another size: read afresh
    assert modelfile.read(path, "test-model", 1)["w"].tolist() == [0.0, 1.0, 2.0, 3.0, 4.0]
