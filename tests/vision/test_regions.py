"""The masks regions are found in (vision/regions.py): a pixel is in the mask of some classes
exactly when its label is one of them, whatever runs the classes make."""

import numpy as np
import pytest

from arena.vision.regions import class_runs, mask_of

EVERY_LABEL = np.arange(256, dtype=np.uint8).reshape(16, 16)  # label k at row k // 16, column k % 16


@pytest.mark.parametrize(
    "classes", [(14,), (8, 10, 12), (22, 23, 24, 25, 21, 27, 28, 29), (0, 1, 255, 254), (0, 255), tuple(range(256))]
)
def test_a_mask_holds_the_pixels_of_its_classes(classes):
    for labels in (EVERY_LABEL, EVERY_LABEL.astype(np.int32)):
        mask = mask_of(labels, classes)
        assert mask.dtype == np.uint8 and mask.shape == (16, 16)
        assert sorted(np.flatnonzero(mask)) == sorted(set(classes))  # pixel k is label k


def test_classes_are_taken_in_runs_of_consecutive_labels():
    assert class_runs((12, 8, 10)) == ((8, 8), (10, 10), (12, 12))
    assert class_runs((0, 1, 255, 254, 1)) == ((0, 1), (254, 255))  # no run wraps past 255
    assert class_runs(tuple(range(256))) == ((0, 255),)
