"""The M Gaussian basis functions of AngryBER's regressors (thesis Sec. 7.3.4, Eq. 7.3.2).

A sample of feature vectors (one row per feasible node of many scenes) is clustered by
hierarchical agglomerative clustering under the standardised Euclidean distance, the
hierarchy is cut into M clusters, and each cluster's mean m_j and per-dimension
variance sigma_j^2 make one Gaussian, Eq. 7.3.2's

    g_j(x) = exp(-sum_r (x_r - m_jr)^2 / (2 sigma_jr^2))              (Eq. 7.3.2)

and the thesis calls the basis functions "normalized Gaussian kernels": the Gaussians
divided by their sum at x, as in a normalised RBF network,

    phi_j(x) = g_j(x) / sum_k g_k(x),        so sum_j phi_j(x) = 1 everywhere.

(The agents' 2014 source normalises likewise.) This matters here: our Gaussians barely
overlap (the variance floor below), so without the division a node unlike every
sampled one has phi about 0 and is predicted the prior's 0 by every regressor, however
much was learned about its kind; on episode-2/12-keep the black bird's pigs were all
predicted 0 and never shot, while a shot at the lowest one earns about 26,000. With the
division such a node takes the weights of the Gaussians nearest to it (each in its own
standardised distance). Far from every centre the g_j underflow to 0, so phi is
computed with the largest exponent taken out first (a softmax of the exponents).

Choices the thesis leaves open, made here:

- **Linkage: average (UPGMA).** The distance between two clusters is the mean of the
  standardised Euclidean distances between their members. Single linkage chains
  (one giant cluster and many singletons: useless bases); centroid, median and Ward
  are defined only for the plain Euclidean metric (scipy refuses them for
  'seuclidean'); complete linkage is dominated by the single farthest pair. Average
  linkage gives compact clusters that follow the data's density.
- **Standardisation:** each dimension's sample variance (a constant dimension counts
  with 1, it adds nothing to any distance).
- **Variance floor:** a cluster's variance along dimension r is at least
  ``VARIANCE_FLOOR`` (10 %) of the sample's variance along r, i.e. its width at least
  a third of the sample's standard deviation. Singletons and clusters of identical
  points (common: x2 and x4 are clipped to [0, 1]) would otherwise give a zero
  variance and a basis function that is 0 everywhere but at one point. On our levels
  the floor binds on every cluster: block sizes repeat exactly, so the sample
  (``arena angryber basis``: 4993 node feature vectors, 2653 distinct) is made of
  tight clumps, narrower than the real game's noisy vision would make them. With a
  floor of 1 % (the first shipped models) the Gaussians did not overlap (at a
  Gaussian's centre the largest other one had a median of 0.003 for angryber1, 0.000
  for angryber2): the regressors learned a table of the node kinds shot in training,
  every other kind kept the prior's 0 (Eq. 7.3.4) and, since UCB's bonus (Eq.
  7.3.10) belongs to the regressor and not to the node, was never shot; which kinds
  a variant ended up preferring was an accident of its training. At 10 % the median
  largest other Gaussian is 0.56 (angryber1) and 0.41 (angryber2): what a regressor
  learns at one node carries over to the similar ones, as Eq. 7.3.1's regression
  over a smooth basis intends.
- **Fewer than M:** the hierarchy cannot be cut into more clusters than the sample has
  distinct points (identical points merge at distance 0), so a sample with k < M
  distinct points gives k basis functions; tied merge heights at the cut can also
  give fewer than M (fcluster never exceeds M).

The fit is deterministic: the same sample (same row order) gives the same basis.

Two Gaussians, at 0 and at 2 with unit variances: at x = 1 they are equal, so each is 1/2;
at x = 0 they are 1 and e^-2, so phi_1(0) = 1 / (1 + e^-2).

>>> basis = GaussianBasis(means=np.array([[0.0], [2.0]]), variances=np.array([[1.0], [1.0]]))
>>> basis.phi(np.array([1.0])).tolist(), bool(np.isclose(basis.phi(np.array([0.0]))[0], 1 / (1 + np.exp(-2))))
([0.5, 0.5], True)
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from scipy.cluster.hierarchy import fcluster, linkage
from scipy.spatial.distance import pdist

from arena.bots import modelfile

FORMAT = "arena-angryber-basis"
VERSION = 1
LINKAGE = "average"
VARIANCE_FLOOR = 0.1  # a cluster's variance >= this fraction of the sample's, per dimension
_METRIC_FREE_LINKAGES = ("average", "complete", "single", "weighted")


@dataclass(frozen=True, eq=False)
class GaussianBasis:
    """M Gaussian basis functions over D features: ``means`` and ``variances`` are M x D."""

    means: np.ndarray
    variances: np.ndarray
    _half_precision: np.ndarray = field(init=False, repr=False)  # 1 / (2 variances), for phi

    def __post_init__(self) -> None:
        means = np.array(self.means, dtype=float)
        variances = np.array(self.variances, dtype=float)
        if means.ndim != 2 or means.shape[0] < 1 or means.shape[1] < 1:
            raise ValueError(f"GaussianBasis: means must be M x D with M, D >= 1, got shape {means.shape}")
        if variances.shape != means.shape:
            raise ValueError(f"GaussianBasis: variances have shape {variances.shape}, means {means.shape}")
        if not np.all(np.isfinite(means)):
            raise ValueError("GaussianBasis: means must be finite")
        if not np.all(np.isfinite(variances) & (variances > 0)):
            raise ValueError("GaussianBasis: variances must be finite and positive")
        object.__setattr__(self, "means", means)
        object.__setattr__(self, "variances", variances)
        object.__setattr__(self, "_half_precision", 0.5 / variances)

    @property
    def M(self) -> int:
        """Number of basis functions."""
        return self.means.shape[0]

    @property
    def D(self) -> int:
        """Dimension of the feature vectors."""
        return self.means.shape[1]

    def phi(self, x: np.ndarray) -> np.ndarray:
        """The normalised Gaussians (Eq. 7.3.2 over their sum) at one feature vector
        (D -> M) or at each row of many (n x D -> n x M); each row sums to 1."""
        x = np.asarray(x, dtype=float)
        if x.ndim not in (1, 2) or x.shape[-1] != self.D:
            raise ValueError(f"phi: expected feature vectors of length {self.D}, got shape {x.shape}")
        rows = np.atleast_2d(x)
        d2 = (rows[:, None, :] - self.means[None, :, :]) ** 2
        exponent = -np.einsum("nmd,md->nm", d2, self._half_precision)
        g = np.exp(exponent - exponent.max(axis=1, keepdims=True))
        out = g / g.sum(axis=1, keepdims=True)
        return out[0] if x.ndim == 1 else out

    @classmethod
    def fit(
        cls, X: np.ndarray, M: int = 150, *, method: str = LINKAGE, variance_floor: float = VARIANCE_FLOOR
    ) -> GaussianBasis:
        """Cluster the sample ``X`` (n x D) into at most ``M`` clusters (see the module
        docstring for the linkage, the standardisation, the floor and when fewer than M
        come out); one basis function per cluster, in fcluster's label order.

        The pairwise distances take n (n - 1) / 2 floats: a sample of a few thousand
        feature vectors is the intended size (5000 rows: 100 MB, a few seconds)."""
        X = np.asarray(X, dtype=float)
        if X.ndim != 2 or X.shape[0] < 1 or X.shape[1] < 1:
            raise ValueError(f"GaussianBasis.fit: X must be n x D with n, D >= 1, got shape {X.shape}")
        if not np.all(np.isfinite(X)):
            bad = tuple(int(i) for i in np.argwhere(~np.isfinite(X))[0])
            raise ValueError(f"GaussianBasis.fit: X has a non-finite value at row {bad[0]}, column {bad[1]}")
        if isinstance(M, bool) or not isinstance(M, (int, np.integer)) or M < 1:
            raise ValueError(f"GaussianBasis.fit: M must be a positive integer, got {M!r}")
        if method not in _METRIC_FREE_LINKAGES:
            raise ValueError(
                f"GaussianBasis.fit: linkage {method!r} is not defined for the standardised "
                f"Euclidean distance; use one of {', '.join(_METRIC_FREE_LINKAGES)}"
            )
        if not variance_floor > 0:
            raise ValueError(f"GaussianBasis.fit: variance_floor must be positive, got {variance_floor!r}")
        scale = X.var(axis=0)
        scale = np.where(scale > 0, scale, 1.0)
        distinct = len(np.unique(X, axis=0))
        if distinct == 1:
            labels = np.ones(len(X), dtype=int)
        else:  # identical points merge at height 0, so a cut into `distinct` clusters keeps them together
            tree = linkage(pdist(X, metric="seuclidean", V=scale), method=method)
            labels = fcluster(tree, t=min(int(M), distinct), criterion="maxclust")
        clusters = [X[labels == label] for label in np.unique(labels)]
        means = np.array([c.mean(axis=0) for c in clusters])
        variances = np.maximum(np.array([c.var(axis=0) for c in clusters]), variance_floor * scale)
        return cls(means, variances)

    def save(self, path: str | Path) -> None:
        """Write the basis to ``path`` (a versioned .npz)."""
        modelfile.write(path, FORMAT, VERSION, self.to_arrays())

    @classmethod
    def load(cls, path: str | Path) -> GaussianBasis:
        """Read a basis written by :meth:`save`; a wrong or corrupt file raises ModelFileError."""
        return cls.from_arrays(modelfile.read(path, FORMAT, VERSION), path)

    def to_arrays(self, prefix: str = "basis_") -> dict[str, np.ndarray]:
        """The basis as named arrays (for a file that holds more than the basis)."""
        return {f"{prefix}means": self.means, f"{prefix}variances": self.variances}

    @classmethod
    def from_arrays(cls, entries: dict[str, np.ndarray], path: str | Path, prefix: str = "basis_") -> GaussianBasis:
        """The basis stored by :meth:`to_arrays` in the entries read from ``path``."""
        means = modelfile.entry(entries, f"{prefix}means", (-1, -1), path)
        variances = modelfile.entry(entries, f"{prefix}variances", means.shape, path)
        try:
            return cls(means, variances)
        except ValueError as exc:
            raise modelfile.ModelFileError(f"{path}: {exc}") from None
