"""arena.rl.bayes: the matrix-normal / inverse-Wishart regression against closed forms and Monte Carlo.

Reference formulas (DeGroot 1970 Sec. 11.10; Minka 2000): posterior C' = C + X X^T,
M' = (M C + Y X^T) C'^-1, W' = W + Y Y^T + M C M^T - M' C' M'^T, n' = n + N; the evidence
log p(Y | X) = -N m / 2 log pi + log Gamma_m(n'/2) - log Gamma_m(n/2) + n/2 log|W| - n'/2 log|W'|
+ m/2 (log|C| - log|C'|); inverse-Wishart moments E[V] = W / (n - m - 1) and
Var(V_ij) = ((n-m+1) W_ij^2 + (n-m-1) W_ii W_jj) / ((n-m)(n-m-1)^2(n-m-3)).
"""

import numpy as np
import pytest
from scipy import stats
from scipy.special import multigammaln

from arena.rl.bayes import BayesianLinearRegression, LinearGaussianPrior, StudentT


def spd(rng, d, ridge=0.5):
    G = rng.standard_normal((d, d))
    return G @ G.T + ridge * np.eye(d)


@pytest.fixture
def prior():
    rng = np.random.default_rng(1)
    m, k = 2, 3
    return BayesianLinearRegression(rng.standard_normal((m, k)), spd(rng, k), spd(rng, m), n=5.0)


def data(rng, N, k=3, m=2):
    A = rng.standard_normal((m, k))
    X = rng.standard_normal((k, N))
    return X, A @ X + 0.3 * rng.standard_normal((m, N))


def test_sequential_updates_equal_the_batch_closed_form(prior):
    X, Y = data(np.random.default_rng(2), 40)
    seq = prior
    for i in range(X.shape[1]):
        seq = seq.update(X[:, i], Y[:, i])
    M, C, W, n = prior.M, prior.C, prior.W, prior.n
    C_post = C + X @ X.T
    M_post = (M @ C + Y @ X.T) @ np.linalg.inv(C_post)
    W_post = W + Y @ Y.T + M @ C @ M.T - M_post @ C_post @ M_post.T
    for model in (seq, prior.update(X[:, :15], Y[:, :15]).update(X[:, 15:], Y[:, 15:]), prior.update(X, Y)):
        np.testing.assert_allclose(model.C, C_post, rtol=1e-10)
        np.testing.assert_allclose(model.M, M_post, rtol=1e-8, atol=1e-10)
        np.testing.assert_allclose(model.W, W_post, rtol=1e-8, atol=1e-10)
        assert model.n == n + 40


def test_the_posterior_of_a_known_model_concentrates_on_it():
    rng = np.random.default_rng(3)
    A = np.array([[0.9, -0.2, 0.1], [0.3, 1.1, -0.5]])
    V = np.array([[0.04, 0.015], [0.015, 0.09]])
    model = LinearGaussianPrior(n_inputs=3, n_outputs=2).model()
    errors = []
    for N in (30, 300, 3000):
        X = np.vstack([rng.uniform(-1, 1, (2, N)), np.ones(N)])
        Y = A @ X + np.linalg.cholesky(V) @ rng.standard_normal((2, N))
        fitted = model.update(X, Y)
        errors.append(np.abs(fitted.M - A).max())
    assert errors[0] > errors[1] > errors[2]
    # standard error of a slope ~ 0.3 / sqrt(N / 3) = 0.01 at N = 3000
    assert errors[2] < 0.04
    np.testing.assert_allclose(fitted.expected_covariance(), V, atol=0.01)


def test_bartlett_inverse_wishart_moments_and_distribution():
    rng = np.random.default_rng(4)
    m, n = 2, 14.0
    W = np.array([[2.0, 0.6], [0.6, 1.0]])
    model = BayesianLinearRegression(np.zeros((m, 1)), np.eye(1), W, n)
    S = np.array([model.sample_covariance(rng) for _ in range(6000)])
    mean = W / (n - m - 1)
    var = ((n - m + 1) * W**2 + (n - m - 1) * np.outer(np.diag(W), np.diag(W))) / (
        (n - m) * (n - m - 1) ** 2 * (n - m - 3)
    )
    np.testing.assert_allclose(model.expected_covariance(), mean)
    np.testing.assert_array_less(np.abs(S.mean(0) - mean), 4 * np.sqrt(var / len(S)))
    np.testing.assert_allclose(S.var(0), var, rtol=0.15)
    reference = stats.invwishart(df=n, scale=W).rvs(size=6000, random_state=5)
    for i, j in ((0, 0), (0, 1), (1, 1)):
        assert stats.ks_2samp(S[:, i, j], reference[:, i, j]).pvalue > 1e-3


def test_posterior_samples_of_the_design_match_its_mean_and_covariance():
    rng = np.random.default_rng(6)
    C = np.array([[4.0, 1.8, 0.5], [1.8, 1.0, 0.2], [0.5, 0.2, 0.5]])  # strongly correlated inputs
    prior = BayesianLinearRegression(rng.standard_normal((2, 3)), C, spd(rng, 2), n=12.0)
    draws = [prior.sample(rng) for _ in range(6000)]
    A = np.array([a for a, _ in draws])
    m, k = prior.M.shape
    # Cov(A_ij, A_kl) = E[V]_ik (C^-1)_jl, i.e. Cov(vec_rows(A)) = E[V] kron C^-1
    cov = np.kron(prior.expected_covariance(), np.linalg.inv(prior.C))
    flat = A.reshape(len(A), m * k)
    np.testing.assert_array_less(np.abs(flat.mean(0) - prior.M.ravel()), 4 * np.sqrt(np.diag(cov) / len(A)))
    np.testing.assert_allclose(np.cov(flat.T), cov, atol=0.08 * np.abs(cov).max())


def test_the_predictive_student_t_matches_sampling_a_model_then_an_output():
    rng = np.random.default_rng(7)
    model = BayesianLinearRegression(rng.standard_normal((2, 3)), spd(rng, 3), spd(rng, 2), n=12.0)
    x = np.array([0.5, -1.0, 1.0])
    pred = model.predictive(x)
    assert pred.dof == 12.0 - 2 + 1
    Y = np.empty((6000, 2))
    for i in range(len(Y)):
        A, V = model.sample(rng)
        Y[i] = A @ x + np.linalg.cholesky(V) @ rng.standard_normal(2)
    C_inv = np.linalg.inv(model.C)
    exact_cov = model.W * (1 + x @ C_inv @ x) / (12.0 - 2 - 1)
    np.testing.assert_allclose(pred.covariance, exact_cov)
    np.testing.assert_array_less(np.abs(Y.mean(0) - model.M @ x), 4 * np.sqrt(np.diag(exact_cov) / len(Y)))
    np.testing.assert_allclose(np.cov(Y.T), exact_cov, rtol=0.1, atol=0.05 * np.abs(exact_cov).max())


def test_log_density_equals_scipy_multivariate_t(prior):
    pred = prior.predictive(np.array([1.0, 0.0, -2.0]))
    reference = stats.multivariate_t(loc=pred.mean, shape=pred.scale, df=pred.dof)
    for y in np.random.default_rng(8).standard_normal((5, 2)) * 3:
        assert pred.logpdf(y) == pytest.approx(reference.logpdf(y), rel=1e-10)


def test_sequential_predictive_log_densities_sum_to_the_closed_form_evidence(prior):
    X, Y = data(np.random.default_rng(9), 25)
    total, model = 0.0, prior
    for i in range(X.shape[1]):
        total += model.predictive(X[:, i]).logpdf(Y[:, i])
        model = model.update(X[:, i], Y[:, i])
    N, m = X.shape[1], 2
    logdet = lambda S: np.linalg.slogdet(S)[1]  # noqa: E731
    evidence = (
        -N * m / 2 * np.log(np.pi)
        + multigammaln(model.n / 2, m)
        - multigammaln(prior.n / 2, m)
        + prior.n / 2 * logdet(prior.W)
        - model.n / 2 * logdet(model.W)
        + m / 2 * (logdet(prior.C) - logdet(model.C))
    )
    assert total == pytest.approx(evidence, rel=1e-9)


def test_defaults_of_the_prior():
    model = LinearGaussianPrior(n_inputs=3, n_outputs=2).model()
    np.testing.assert_array_equal(model.M, np.zeros((2, 3)))
    np.testing.assert_array_equal(model.C, 1e-3 * np.eye(3))
    np.testing.assert_array_equal(model.W, 1e-3 * np.eye(2))
    assert model.n == 4.0
    np.testing.assert_allclose(model.expected_covariance(), 1e-3 * np.eye(2))


@pytest.mark.parametrize(
    "call, message",
    [
        (lambda: LinearGaussianPrior(n_inputs=0, n_outputs=2), "n_inputs"),
        (lambda: LinearGaussianPrior(n_inputs=2, n_outputs=2, precision=0.0), "precision"),
        (lambda: LinearGaussianPrior(n_inputs=2, n_outputs=3, dof=2.0), "dof must exceed"),
        (lambda: BayesianLinearRegression(np.zeros((2, 3)), np.eye(2), np.eye(2), 3), "C"),
        (lambda: BayesianLinearRegression(np.zeros((2, 3)), -np.eye(3), np.eye(2), 3), "positive definite"),
        (lambda: LinearGaussianPrior(3, 2).model().update(np.ones((3, 4)), np.ones((2, 5))), r"X \(3 x N\)"),
        (lambda: LinearGaussianPrior(3, 2).model().update(np.full(3, np.nan), np.ones(2)), "finite"),
        (lambda: LinearGaussianPrior(3, 2).model().predictive(np.ones(2)), r"shape \(3,\)"),
        (lambda: StudentT(np.zeros(2), np.eye(2), 2.0).covariance, "dof > 2"),
        (lambda: LinearGaussianPrior(2, 3, dof=3.0).model().expected_covariance(), "n > m \\+ 1"),
    ],
)
def test_bad_input_is_rejected_with_a_clear_message(call, message):
    with pytest.raises(ValueError, match=message):
        call()


def test_ill_conditioned_inputs_match_a_qr_solution_and_keep_the_scale_above_the_prior():
    # With M = 0 and C = c I the posterior is ridge regression: M' solves the stacked least
    # squares [X^T; sqrt(c) I] A^T = [Y^T; 0] and W' = W + its residual's outer product,
    # computed here by QR (lstsq), which is stable. Inputs x = [s, 1] with s in 1e4 +- 1 make
    # C' nearly singular; the subtractive form W + Y Y^T + M C M^T - M' C' M'^T comes out
    # indefinite here, while W' - W is a sum of outer products and must stay PSD.
    rng = np.random.default_rng(10)
    s = 1e4 + rng.uniform(-1, 1, 20000)
    X = np.vstack([s, np.ones_like(s)])
    Y = np.array([[1.0, 2.0], [0.5, -1.0]]) @ X + 1e-4 * rng.standard_normal((2, 20000))
    prior = LinearGaussianPrior(n_inputs=2, n_outputs=2, precision=1e-3, scale=1e-3).model()
    model = prior
    for i in range(0, 20000, 100):
        model = model.update(X[:, i : i + 100], Y[:, i : i + 100])
    stacked = np.vstack([X.T, np.sqrt(1e-3) * np.eye(2)])
    target = np.vstack([Y.T, np.zeros((2, 2))])
    M_qr = np.linalg.lstsq(stacked, target, rcond=None)[0].T
    residual = target - stacked @ M_qr.T
    np.testing.assert_allclose(model.M, M_qr, atol=2e-3)
    np.testing.assert_allclose(model.W, 1e-3 * np.eye(2) + residual.T @ residual, rtol=1e-3)
    assert np.linalg.eigvalsh(model.W - prior.W).min() > -1e-12
