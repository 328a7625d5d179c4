"""AngryBER's basis, Bayesian regressors, UCB and model files (thesis Secs. 7.3.4, 7.3.6)."""

import math

import numpy as np
import pytest

from arena.bots.angryber.basis import VARIANCE_FLOOR, GaussianBasis
from arena.bots.angryber.ensemble import BIRDS, TARGET_CLASSES, BayesianRegressor, Ensemble, batch_posterior
from arena.bots.modelfile import ModelFileError

# --- the basis (Eq. 7.3.2) ---------------------------------------------------------------


def test_phi_is_eq_7_3_2_normalised():
    """Eq. 7.3.2's Gaussians g_j divided by their sum (the thesis' "normalized Gaussian kernels")."""
    means = np.array([[0.0, 0.0], [1.0, -2.0]])
    variances = np.array([[1.0, 4.0], [0.25, 1.0]])
    basis = GaussianBasis(means, variances)
    x = np.array([[1.0, 2.0], [0.5, -1.0]])
    g = np.array(
        [
            [math.exp(-(1 / 2 + 4 / 8)), math.exp(-(0 / 0.5 + 16 / 2))],
            [math.exp(-(0.25 / 2 + 1 / 8)), math.exp(-(0.25 / 0.5 + 1 / 2))],
        ]
    )
    expected = g / g.sum(axis=1, keepdims=True)
    np.testing.assert_allclose(basis.phi(x), expected, rtol=1e-12)
    np.testing.assert_allclose(basis.phi(x[1]), expected[1], rtol=1e-12)
    # at m_1 the other Gaussian is exp(-(1/0.5 + 4/2)) = e^-4, so phi_1(m_1) = 1 / (1 + e^-4)
    assert basis.phi(means[0])[0] == pytest.approx(1 / (1 + math.exp(-4)), rel=1e-12)
    # far from both, where both Gaussians underflow to 0: the one nearer in its own
    # standardised distance (100^2/2 + 100^2/8 = 6250 against 99^2/0.5 + 102^2/2 = 24804) takes all
    np.testing.assert_array_equal(basis.phi(np.array([100.0, 100.0])), [1.0, 0.0])
    with pytest.raises(ValueError, match="length 2"):
        basis.phi(np.zeros(3))


def test_clustering_recovers_well_separated_blobs():
    rng = np.random.default_rng(7)
    centres = np.array([[0.0, 0.0, 0.0], [10.0, 0.0, 0.5], [0.0, 100.0, 1.0]])
    stds = np.array([[1.0, 5.0, 0.05], [0.5, 2.0, 0.02], [2.0, 1.0, 0.1]])
    blobs = [c + s * rng.standard_normal((150, 3)) for c, s in zip(centres, stds)]
    X = np.concatenate(blobs)[rng.permutation(450)]
    basis = GaussianBasis.fit(X, M=3)
    assert basis.M == 3 and basis.D == 3
    order = [int(np.argmin(np.abs(basis.means - c).sum(axis=1))) for c in centres]
    assert sorted(order) == [0, 1, 2]
    floor = VARIANCE_FLOOR * X.var(axis=0)
    for blob, j in zip(blobs, order):
        # the clusters are the blobs: their statistics are the blobs' own, exactly
        np.testing.assert_allclose(basis.means[j], blob.mean(axis=0), rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(basis.variances[j], np.maximum(blob.var(axis=0), floor), rtol=1e-12)
    # the narrowest blob along y (std 1 of a sample spread over 0..100) is raised to the floor
    assert basis.variances[order[2], 1] == floor[1] > blobs[2][:, 1].var()
    for c, s, j in zip(centres, stds, order):  # and close to the generating Gaussians
        assert np.all(np.abs(basis.means[j] - c) < 4 * s / math.sqrt(150))
        assert np.all((np.abs(basis.variances[j] / s**2 - 1) < 0.35) | (basis.variances[j] == floor))


def test_fewer_distinct_points_than_M_and_the_variance_floor():
    X = np.array([[0.0], [0.0], [2.0], [0.0]])
    basis = GaussianBasis.fit(X, M=5)
    assert basis.M == 2  # two distinct points, two basis functions
    sample_var = np.var([0.0, 0.0, 2.0, 0.0])  # = 0.75
    assert sorted(basis.means[:, 0]) == [0.0, 2.0]
    np.testing.assert_allclose(basis.variances[:, 0], [VARIANCE_FLOOR * sample_var] * 2, rtol=1e-12)
    assert GaussianBasis.fit(np.tile(X, (3, 1)), M=5).M == 2  # also when the sample is larger than M
    one = GaussianBasis.fit(np.array([[3.0, 4.0]]), M=150)
    assert one.M == 1 and one.means.tolist() == [[3.0, 4.0]]
    assert one.variances.tolist() == [[VARIANCE_FLOOR, VARIANCE_FLOOR]]  # constant columns count with 1


def test_fit_is_deterministic_and_gives_M_functions():
    X = np.random.default_rng(3).random((600, 3)) * [800.0, 1.0, 1.0]
    a, b = GaussianBasis.fit(X, M=40), GaussianBasis.fit(X, M=40)
    assert a.M == 40
    assert np.array_equal(a.means, b.means) and np.array_equal(a.variances, b.variances)
    assert np.all(a.variances > 0)


def test_fit_rejects_bad_input():
    with pytest.raises(ValueError, match="row 1, column 0"):
        GaussianBasis.fit(np.array([[0.0], [np.nan]]))
    with pytest.raises(ValueError, match="'ward' is not defined"):
        GaussianBasis.fit(np.zeros((3, 2)), method="ward")
    with pytest.raises(ValueError, match="positive integer"):
        GaussianBasis.fit(np.zeros((3, 2)), M=0)
    with pytest.raises(ValueError, match="n x D"):
        GaussianBasis.fit(np.zeros(3))


# --- one regressor (Eqs. 7.3.6-7.3.8, 7.3.14-7.3.15) --------------------------------------


@pytest.mark.parametrize("M, n", [(150, 60), (150, 400), (8, 30)])
def test_recursive_posterior_equals_batch_posterior(M, n):
    rng = np.random.default_rng(M + n)
    Phi = rng.random((n, M)) ** 4  # sparse-ish, like Gaussian basis values
    t = rng.random(n) * 60_000.0
    reg = BayesianRegressor(M)
    for phi, score in zip(Phi, t):
        reg.update(phi, score)
    mu, Sigma = batch_posterior(Phi, t, reg.alpha, reg.beta)
    assert reg.n == n
    np.testing.assert_allclose(reg.mu, mu, rtol=1e-8, atol=1e-8 * np.abs(mu).max())
    np.testing.assert_allclose(reg.covariance, Sigma, rtol=1e-8, atol=1e-8 * np.abs(Sigma).max())


def test_batch_posterior_one_weight_by_hand():
    # M = 1: Sigma = 1 / (alpha + beta sum phi^2), mu = beta Sigma sum phi t
    mu, Sigma = batch_posterior(np.array([[1.0], [2.0]]), np.array([3.0, 5.0]), alpha=0.5, beta=2.0)
    assert Sigma[0, 0] == pytest.approx(1 / (0.5 + 2 * (1 + 4)))
    assert mu[0] == pytest.approx(2 * (3 + 10) / 10.5)


def test_predictive_mean_and_variance_by_hand():
    reg = BayesianRegressor(2, alpha=1.0, beta=2.0)
    reg.update(np.array([1.0, 0.0]), 3.0)
    # A = diag(1 + 2, 1), b = (2 * 3, 0): mu = (2, 0), Sigma = diag(1/3, 1)
    np.testing.assert_allclose(reg.mu, [2.0, 0.0], atol=1e-15)
    np.testing.assert_allclose(reg.covariance, np.diag([1 / 3, 1.0]), atol=1e-15)
    q = np.array([[1.0, 1.0], [0.5, 2.0]])
    np.testing.assert_allclose(reg.mean(q), [2.0, 1.0], rtol=1e-14)
    np.testing.assert_allclose(reg.variance(q), [0.5 + 1 / 3 + 1, 0.5 + 0.25 / 3 + 4], rtol=1e-14)
    assert reg.variance(q[0]) == pytest.approx(0.5 + 1 / 3 + 1, rel=1e-14)
    with pytest.raises(ValueError, match="finite"):
        reg.update(np.array([1.0, 0.0]), float("nan"))


# --- the ensemble and UCB (Eq. 7.3.10) ----------------------------------------------------


def one_basis() -> GaussianBasis:
    """One basis function over one feature: normalised, phi(x) = 1 at every x."""
    return GaussianBasis(np.zeros((1, 1)), np.ones((1, 1)))


def test_ensemble_has_35_regressors():
    ens = Ensemble(one_basis())
    assert len(ens.regressors) == 35 == len(TARGET_CLASSES) * len(BIRDS)
    assert ens.N == 0 and ens.C == 3000.0
    with pytest.raises(ValueError, match="unknown target class 'glass'"):
        ens.regressor("glass", "red")
    with pytest.raises(ValueError, match="unknown bird 'green'"):
        ens.update("pig", "green", np.zeros(1), 5000)
    with pytest.raises(ValueError, match="must all have length 1"):
        ens.ucb([("pig", "red", np.zeros(1)), ("pig", "red", np.zeros(2))])


def test_ucb_arithmetic_by_hand():
    ens = Ensemble(one_basis(), alpha=1e-8, beta=4e-8, C=3000.0)  # alpha / beta = 1/4
    for score in (5000, 5000, 5000):
        ens.update("pig", "red", np.array([0.0]), score)  # phi = 1
    ens.update("wood", "red", np.array([0.0]), 500)
    assert ens.N == 4 and ens.regressor("pig", "red").n == 3 and ens.regressor("wood", "red").n == 1
    mu_pig = 15000 / (3 + 0.25)  # sum phi t / (sum phi^2 + alpha / beta)
    mu_wood = 500 / (1 + 0.25)
    candidates = [("wood", "red", np.array([0.0])), ("pig", "red", np.array([1.0])), ("pig", "red", np.array([0.0]))]
    expected = [
        mu_wood + 3000 * math.sqrt(2 * math.log(4) / 1),
        mu_pig + 3000 * math.sqrt(2 * math.log(4) / 3),
        mu_pig + 3000 * math.sqrt(2 * math.log(4) / 3),
    ]
    np.testing.assert_allclose(ens.ucb(candidates), expected, rtol=1e-12)
    # 5395.3, 7499.4, 7499.4: the pig beats the wood despite the wood's larger bonus; the
    # two pigs tie (one basis function is 1 everywhere) and the earlier one is chosen
    assert ens.choose(candidates[:2]) == 1 and ens.choose(candidates) == 1
    mean, var = ens.predict(candidates[:1])
    assert mean[0] == pytest.approx(mu_wood) and var[0] == pytest.approx(5000**2 * (1 + 1 / 1.25))


def test_unplayed_arms_first_and_ties_by_order():
    ens = Ensemble(one_basis())
    candidates = [("stone", "blue", np.array([0.0])), ("pig", "blue", np.array([0.0]))]
    assert np.all(np.isinf(ens.ucb(candidates)))  # N = 0: every arm unplayed
    assert ens.choose(candidates) == 0
    ens.update("pig", "blue", np.array([0.0]), 30_000)
    played = ("pig", "blue", np.array([0.0]))
    assert ens.ucb([played])[0] == pytest.approx(30_000 / 1.25)  # N = n = 1: ln 1 = 0, no bonus
    assert ens.choose([played, ("stone", "blue", np.array([0.0]))]) == 1  # the unplayed one first
    assert ens.choose([played, ("tnt", "blue", np.array([0.0])), ("ice", "blue", np.array([0.0]))]) == 1
    with pytest.raises(ValueError, match="no candidates"):
        ens.choose([])


# --- model files ----------------------------------------------------------------------------


def trained(rng: np.random.Generator) -> Ensemble:
    basis = GaussianBasis.fit(rng.random((200, 3)), M=20)
    ens = Ensemble(basis, variant="angryber2")
    for _ in range(50):
        ens.update(TARGET_CLASSES[rng.integers(7)], BIRDS[rng.integers(5)], rng.random(3), rng.integers(60_000))
    return ens


def test_save_load_round_trip(tmp_path):
    rng = np.random.default_rng(11)
    ens = trained(rng)
    path = tmp_path / "model.npz"
    ens.save(path)
    back = Ensemble.load(path)
    assert (back.variant, back.alpha, back.beta, back.C, back.N) == ("angryber2", ens.alpha, ens.beta, 3000.0, 50)
    assert np.array_equal(back.basis.means, ens.basis.means)
    assert np.array_equal(back.basis.variances, ens.basis.variances)
    for key, reg in ens.regressors.items():
        other = back.regressors[key]
        assert other.n == reg.n and np.array_equal(other.mu, reg.mu)
        assert np.array_equal(other.precision, reg.precision)
    candidates = [(c, "yellow", rng.random(3)) for c in TARGET_CLASSES]
    assert np.array_equal(back.ucb(candidates), ens.ucb(candidates))
    for model in (ens, back):  # learning goes on from the loaded state
        model.update("pig", "yellow", np.array([0.5, 0.5, 0.5]), 12_000)
    np.testing.assert_allclose(back.regressor("pig", "yellow").mu, ens.regressor("pig", "yellow").mu, rtol=1e-9)
    basis_path = tmp_path / "basis.npz"
    ens.basis.save(basis_path)
    assert np.array_equal(GaussianBasis.load(basis_path).means, ens.basis.means)


def test_wrong_or_corrupt_files_say_what_and_where(tmp_path):
    ens = trained(np.random.default_rng(5))
    good = tmp_path / "model.npz"
    ens.save(good)
    garbage = tmp_path / "garbage.npz"
    garbage.write_bytes(b"this is not a model")
    truncated = tmp_path / "truncated.npz"
    truncated.write_bytes(good.read_bytes()[: good.stat().st_size // 2])
    basis_only = tmp_path / "basis.npz"
    ens.basis.save(basis_only)
    cases = [
        (garbage, "not a readable .npz"),
        (truncated, "npz"),
        (basis_only, "'arena-angryber-basis' file"),
        (tmp_path / "missing.npz", "no such file"),
    ]
    for path, what in cases:
        with pytest.raises(ModelFileError, match=what) as err:
            Ensemble.load(path)
        assert str(path) in str(err.value)

    def tampered(name, **changes):
        with np.load(good) as data:
            entries = {k: data[k] for k in data.files}
        entries.update(changes)
        path = tmp_path / f"{name}.npz"
        np.savez(path, **entries)
        return path

    with np.load(good) as data:
        packed, n = data["precision_upper"], data["n"]
    bad = packed.copy()
    bad[3] = -bad[3]
    cases = [
        (tampered("version", version=np.int64(99)), "unsupported arena-angryber-model version"),
        (tampered("shape", precision_upper=packed[:, :5]), "'precision_upper' has shape"),
        (tampered("counts", N=np.int64(int(n.sum()) + 1)), "disagree"),
        (tampered("pd", precision_upper=bad), r"regressor \('ice', 'black'\): precision is not positive definite"),
        (tampered("nan", mu=np.full((35, 20), np.nan)), "non-finite"),
        (tampered("order", birds=np.array(BIRDS[::-1])), "birds .* differ"),
    ]
    for path, what in cases:
        with pytest.raises(ModelFileError, match=what) as err:
            Ensemble.load(path)
        assert str(path) in str(err.value)


def test_neighbouring_clumps_share_what_is_learned():
    """Two clumps of identical points, at 0 and 1: the sample's variance is 1/4, each
    cluster's variance the floor of a tenth of it, 1/40 (a cluster of identical points has
    none of its own). A quarter of the way from one clump to the other the normalised
    Gaussians (Eq. 7.3.2 over their sum) are in the ratio exp((0.75^2 - 0.25^2) / (2 / 40))
    = e^10; half-way they are equal."""
    basis = GaussianBasis.fit(np.array([[0.0]] * 5 + [[1.0]] * 5), M=2)
    np.testing.assert_allclose(basis.variances[:, 0], [1 / 40, 1 / 40], rtol=1e-12)
    near_first = basis.phi(np.array([0.25 if basis.means[0, 0] == 0 else 0.75]))
    np.testing.assert_allclose(near_first, [1 / (1 + np.exp(-10)), np.exp(-10) / (1 + np.exp(-10))], rtol=1e-9)
    np.testing.assert_allclose(basis.phi(np.array([0.5])), [0.5, 0.5], rtol=1e-12)


def test_an_ensemble_split_by_trajectory_gives_each_trajectory_its_own_arm(tmp_path):
    # one Gaussian at 0, so phi = 1 everywhere: one score t moves the played arm's mean to
    # t / (1 + alpha / beta) = t / 1.25 (Eq. 7.3.6) and, with N = n = 1, its bonus is 0
    basis = GaussianBasis(np.zeros((1, 1)), np.ones((1, 1)))
    low, high = ("pig", "red", np.array([0.0]), "low"), ("pig", "red", np.array([0.0]), "high")
    plain, split = Ensemble(basis), Ensemble(basis, by_trajectory=True)
    assert len(plain.regressors) == 35 and len(split.regressors) == 70
    for ens in (plain, split):
        ens.update("pig", "red", np.array([0.0]), 30_000, "high")
    assert list(plain.ucb([low, high])) == pytest.approx([24_000, 24_000])  # one arm for both
    assert list(split.ucb([low, high])) == [math.inf, pytest.approx(24_000)]  # the low shot unplayed
    assert split.regressor("pig", "red", "low").n == 0 and split.regressor("pig", "red", "high").n == 1
    split.save(tmp_path / "split.npz")
    back = Ensemble.load(tmp_path / "split.npz")
    assert back.by_trajectory and list(back.ucb([low, high])) == list(split.ucb([low, high]))
    plain.save(tmp_path / "plain.npz")
    assert not Ensemble.load(tmp_path / "plain.npz").by_trajectory
