"""Inbetween frames: Type I (two keys) and Type II (one drawing) along paths (SPEC section 4).

Everything is vectorised over all points and all frames at once: each frame is one complex
affine map of each key, so the frames are one broadcast.

Type I, frame j of m (λ_j = j/m):

    A^s_ij = m^s_j (S_i − S_base) + q_j,  m^s_j = (P_j − q_j)/(S_tip − S_base)
    A^e_ij = m^e_j (e_i − e_base) + q_j,  m^e_j = (P_j − q_j)/(e_tip − e_base)
    A_ij   = (1 − λ_j) A^s_ij + λ_j A^e_ij

(the OCR's "+ S_i" is "+ q_j"). Type II: A_ij = W^j (S'_i − S'_base) + Q'_j.

Beyond the paper: where the animator drew no path, Type I makes it from the keys (the
paper's Type I always has hand-drawn paths; straight default paths were ours, and they
shrink a turning figure to a point at half a revolution). The similarity carrying the first
key's base -> tip onto the second's is interpolated evenly: the reference vector turns and
scales as a logarithmic spiral (:func:`.similarity.spiral_paths`), the shorter way or by
the part's ``turn``. ``keep_size`` makes drawn paths that are out of step keep the size.

The part tree (parts, their nesting and checks, the similarities composed down it) is in
:mod:`.parts`, each part's motion (paths, timing, spirals made from the keys) in
:mod:`.part_motion`; :class:`Part` is importable from here as before.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from typing import Literal, overload

import numpy as np
from numpy.typing import ArrayLike

from .._types import ComplexArray, FloatArray
from ..limits import MAX_INBETWEEN_BYTES, describe_bytes
from .drawing import Drawing, DrawingError, point_index
from .part_motion import KeyEnds, PartMotion, frame_count, log_linear_size, resolve_motion
from .parts import (
    Part,
    PathLike,
    check_parts,
    compose,
    parent_first_order,
    part_similarity,
    pull_back,
    reference_vector,
)
from .similarity import PathsAbout, to_complex
from .timing import Timing

__all__ = [
    "Frames",
    "Part",
    "first_difference",
    "inbetween",
    "type1",
    "type2",
]


BlendMethod = Literal["similarity", "linear"]


class Frames(Sequence[Drawing]):
    """m+1 frames backed by one (m+1, n) complex array; indexing builds a Drawing.

    ``widths`` are the frames' width factors, (m+1, n), where the keys' line weights blend
    (Type I keys that carry :attr:`Drawing.widths`); None: each frame has the template's."""

    def __init__(
        self, template: Drawing, z: ComplexArray, widths: FloatArray | None = None
    ) -> None:
        self._template = template
        self._z = z
        self._widths = widths

    @property
    def widths(self) -> FloatArray | None:
        """The width factors of every frame, (m+1, n), or None (the template's in each)."""
        return self._widths

    @property
    def points(self) -> FloatArray:
        """All frames' coordinates as an (m+1, n, 2) array."""
        return np.stack([self._z.real, self._z.imag], axis=-1)

    @property
    def complex(self) -> ComplexArray:
        return self._z

    @property
    def template(self) -> Drawing:
        return self._template

    def __len__(self) -> int:
        return len(self._z)

    @overload
    def __getitem__(self, j: int) -> Drawing: ...
    @overload
    def __getitem__(self, j: slice) -> list[Drawing]: ...
    def __getitem__(self, j: int | slice) -> Drawing | list[Drawing]:
        if isinstance(j, slice):
            return [self[k] for k in range(*j.indices(len(self)))]
        zj = self._z[j]
        out = self._template.with_points(np.stack([zj.real, zj.imag], axis=-1))
        return out if self._widths is None else out.with_widths(self._widths[j])

    def __iter__(self) -> Iterator[Drawing]:
        for j in range(len(self)):
            yield self[j]

    def __repr__(self) -> str:
        return f"Frames({len(self)} frames of {len(self._template)} points)"


def first_difference(a: Drawing, b: Drawing) -> str | None:
    """Why two drawings do not correspond point by point, or None if they do."""
    if a.same_structure(b):
        return None
    sa, sb = a.strokes, b.strokes
    for s in range(min(len(sa), len(sb))):
        ra, rb = sa[s], sb[s]
        if len(ra) != len(rb) or ra.start != rb.start:
            return f"stroke {s} has {len(ra)} points in one and {len(rb)} in the other"
        if not np.array_equal(a.codes[list(ra)], b.codes[list(rb)]):
            i = next(i for i in ra if a.codes[i] != b.codes[i])
            return f"stroke {s} differs in kind at point {i} ({a.kinds[i]} vs {b.kinds[i]})"
        if a.closed[s] != b.closed[s]:
            return f"stroke {s} is closed in one and open in the other"
    return f"one has {len(sa)} strokes and the other {len(sb)}"


def _require_correspondence(start: Drawing, end: Drawing) -> None:
    why = first_difference(start, end)
    if why is not None:
        raise DrawingError(
            f"the keys do not correspond point by point: the first has {len(start)} points, "
            f"the second {len(end)}; {why}. Use inbetweener.align(a, b) to resample them."
        )


def _ref_point(z: ComplexArray, point: int | tuple[float, float], *, what: str) -> complex:
    if isinstance(point, (int, np.integer)) and not isinstance(point, bool):
        return complex(z[point_index(point, len(z), what=what)])
    xy = np.asarray(point, dtype=np.float64)
    if xy.shape != (2,) or not np.isfinite(xy).all():
        raise DrawingError(f"{what}: expected a point index or finite (x, y), got {point!r}")
    return complex(xy[0], xy[1])


def _affine_frames(
    coefficients: Sequence[ArrayLike], keys: Sequence[ComplexArray | None]
) -> ComplexArray:
    """Σ_k c_k[j]·key_k[i] for every frame j and point i, as one (m+1, K) @ (K, n) product.

    ``None`` stands for a key of ones (the translation). One matrix product writes the
    output once, which is what makes all frames at once faster than a loop over frames.
    """
    n = next(len(k) for k in keys if k is not None)
    coef = np.stack(
        [
            np.broadcast_to(np.asarray(c, dtype=np.complex128), np.shape(coefficients[0]))
            for c in coefficients
        ],
        axis=1,
    )
    basis = np.stack([k if k is not None else np.ones(n, dtype=np.complex128) for k in keys])
    out: ComplexArray = coef @ basis
    return out


def _type1_z(
    s: ComplexArray,
    e: ComplexArray,
    ends_s: tuple[complex, complex],
    ends_e: tuple[complex, complex],
    pz: ComplexArray,
    qz: ComplexArray,
    lam: FloatArray,
    *,
    method: BlendMethod,
    label: str,
    names: tuple[str, str],
) -> ComplexArray:
    """Frames (rows, len(s)) of one Type I part; ``ends_*`` are each key's (tip, base) and
    ``lam`` the blend of the keys at each row (the part's timing)."""
    if method == "linear":
        return _affine_frames([1.0 - lam, lam], [s, e])
    (tip_s, base_s), (tip_e, base_e) = ends_s, ends_e
    ref_s = reference_vector(
        tip_s, base_s, key="the first key", part=label, tip_name=names[0], base_name=names[1]
    )
    ref_e = reference_vector(
        tip_e, base_e, key="the second key", part=label, tip_name=names[0], base_name=names[1]
    )
    v = pz - qz
    # A_j = α_j·(S − S_base) + β_j·(e − e_base) + q_j with α_j = (1 − λ_j)·v_j/ref_s and
    # β_j = λ_j·v_j/ref_e: every frame is one complex affine map of the two keys.
    alpha = (1.0 - lam) * v / ref_s
    beta = lam * v / ref_e
    return _affine_frames([alpha, beta, qz - alpha * base_s - beta * base_e], [s, e, None])


def type1(
    start: Drawing,
    end: Drawing,
    *,
    tip: int,
    base: int,
    tip_path: PathLike | None = None,
    base_path: PathLike | None = None,
    frames: int | None = None,
    timing: Timing | None = None,
    method: BlendMethod = "similarity",
    turn: float | None = None,
    paths_about: PathsAbout = "centre",
    keep_size: bool = False,
    at: ArrayLike | None = None,
) -> Frames:
    """Type I inbetweens of two corresponding keys (SPEC section 4): m+1 frames.

    ``tip_path`` and ``base_path`` give the positions P_j and q_j of the representative
    points ``tip`` and ``base``: (m+1, 2) arrays, or MotionPaths timed by ``timing`` over
    ``frames`` frames. The keys' shapes blend by the same timing as the points move.
    A path left out is made from the keys (beyond the paper: the paper's paths are always
    drawn): the reference vector turns and scales evenly, the shorter way or by ``turn``
    degrees (see :class:`Part`); with neither path, the reference vector's centre moves on
    a straight line, or with ``paths_about="fixed_point"`` every frame is the similarity
    carrying the first key onto the second carried evenly about its fixed point
    (:func:`.similarity.spiral_paths`). ``keep_size`` (see
    :func:`inbetween`) keeps the reference vector's length log-linear along drawn paths.
    ``method="linear"`` is the plain point-by-point blend, for comparison. ``at`` evaluates
    only the given frame positions (reals in [0, m]).
    """
    return inbetween(
        start,
        end,
        parts=[
            Part(
                0,
                len(start) - 1,
                tip=tip,
                base=base,
                tip_path=tip_path,
                base_path=base_path,
                timing=timing,
                turn=turn,
                about=paths_about,
            )
        ],
        frames=frames,
        method=method,
        keep_size=keep_size,
        at=at,
    )


def type2(
    drawing: Drawing,
    *,
    tip: int | tuple[float, float],
    base: int | tuple[float, float],
    tip_path: PathLike,
    base_path: PathLike,
    frames: int | None = None,
    timing: Timing | None = None,
    at: ArrayLike | None = None,
) -> Frames:
    """Type II: one drawing carried along the paths, its shape kept exactly (SPEC section 4).

    The reference vector runs from ``base`` to ``tip`` (point indices or coordinates); frame
    j carries it onto q_j -> P_j.
    """
    return inbetween(
        drawing,
        None,
        parts=[
            Part(
                0,
                len(drawing) - 1,
                tip=tip,
                base=base,
                tip_path=tip_path,
                base_path=base_path,
                timing=timing,
            )
        ],
        frames=frames,
        at=at,
    )


def _check_frames_argument(frames: object) -> None:
    if frames is None:
        return
    if isinstance(frames, (bool, np.bool_)) or not isinstance(frames, (int, np.integer)):
        raise DrawingError(
            f"frames: expected a whole number of frames, got {type(frames).__name__} "
            f"{str(frames)[:40]!r}"
        )


def _positions(at: ArrayLike, m: int) -> FloatArray:
    """``at`` as frame positions in 0 … m, or a DrawingError naming ``at``."""
    try:
        j = np.atleast_1d(np.asarray(at, dtype=np.float64))
    except (TypeError, ValueError, OverflowError):
        raise DrawingError(
            f"at: expected frame positions (numbers in 0 … {m}), got {str(at)[:60]!r}"
        ) from None
    if j.ndim != 1:
        raise DrawingError(f"at: expected a flat list of frame positions, got shape {j.shape}")
    bad = ~np.isfinite(j) | (j < 0) | (j > m)
    if np.any(bad):
        raise DrawingError(
            f"at: frame positions must lie in 0 … {m}; at[{int(np.argmax(bad))}] is "
            f"{j[np.argmax(bad)]:g}"
        )
    return j


def _check_drawings(start: object, end: object, parts: object) -> None:
    if not isinstance(start, Drawing):
        raise DrawingError(f"start: expected a Drawing, got {type(start).__name__}")
    if end is not None and not isinstance(end, Drawing):
        raise DrawingError(f"end: expected a Drawing or None, got {type(end).__name__}")
    if isinstance(parts, (str, bytes)) or not isinstance(parts, Sequence):
        raise DrawingError(f"parts: expected a list of Part, got {type(parts).__name__}")
    for k, part in enumerate(parts):
        if not isinstance(part, Part):
            raise DrawingError(f"parts[{k}]: expected a Part, got {type(part).__name__}")


def inbetween(
    start: Drawing,
    end: Drawing | None,
    *,
    parts: Sequence[Part],
    frames: int | None = None,
    method: BlendMethod = "similarity",
    keep_size: bool = False,
    at: ArrayLike | None = None,
) -> Frames:
    """Frames of any number of moving parts: Type I with two keys, Type II with ``end=None``.

    Each part's shape blends between the keys by its own timing, the same fractions by which
    its representative points move along their paths (SPEC section 4). Points in no part
    blend linearly in time (Type I) or are held (Type II). Parts may share only a
    representative point, which then must follow the same path in both, so the picture
    stays connected. A part with a ``parent`` moves relative to that part (composed
    transforms, to any depth). ``at`` evaluates only the given frame positions (reals in
    [0, m], e.g. for another frame rate); by default every whole frame j = 0..m.

    In Type I a part's paths may be left out: they are made from the keys (see
    :class:`Part`). ``keep_size`` (beyond the paper) is for drawn paths whose timings are out
    of step, which makes the figure's size pulse: the reference vector keeps its direction
    from the paths but its length goes log-linearly from the first key's to the second's,
    |ref_s|^(1−λ)·|ref_e|^λ, measured from the base (from the tip if only the tip is held
    to a parent; a part held to its parent by both is left alone). With paths made from
    the keys it changes nothing.
    """
    _check_drawings(start, end, parts)
    _check_frames_argument(frames)
    n = len(start)
    if end is not None:
        _require_correspondence(start, end)
    m1 = frame_count(parts, frames)
    m = m1 - 1
    given = None if at is None else _positions(at, m)
    count = m1 if given is None else len(given)
    if count * n * 16 > MAX_INBETWEEN_BYTES:
        raise DrawingError(
            f"{'frames' if at is None else 'at'}: {count:,} frames of {n:,} points would be "
            f"{describe_bytes(count * n * 16)} at once; at most "
            f"{describe_bytes(MAX_INBETWEEN_BYTES)}: ask for fewer positions at a time with at="
        )
    s = to_complex(start.points)
    e = to_complex(end.points) if end is not None else s
    j = np.arange(m1, dtype=np.float64) if given is None else given
    owner = check_parts(parts, n, end is not None)
    order = parent_first_order(parts)
    free = np.flatnonzero(owner < 0)
    # Allocated on first need: a part spanning the whole picture (the usual Type I) is
    # computed straight into its own array, which becomes the result without a copy.
    out: ComplexArray | None = None
    if len(free) or not any(p.first == 0 and p.last == n - 1 for p in parts):
        out = np.empty((len(j), n), dtype=np.complex128)
    if len(free) and out is not None:
        if end is None:
            out[:, free] = s[free]
        else:
            lam = j / m
            out[:, free] = _affine_frames([1.0 - lam, lam], [s[free], e[free]])
    # The line weights blend as the points do: by each part's timing, linearly in time
    # for points in no part (beyond the paper; only when a key carries width factors).
    weights: FloatArray | None = None
    if end is not None and (start.widths is not None or end.widths is not None):
        ws, we = start.width_factors, end.width_factors
        weights = np.empty((len(j), n), dtype=np.float64)
        if len(free):
            lam_free = (j / m)[:, None]
            weights[:, free] = (1.0 - lam_free) * ws[free] + lam_free * we[free]
    motions: dict[int, PartMotion] = {}
    for k in order:
        part = parts[k]
        label = f"part {k}"
        lo, hi = part.first, part.last + 1
        parent = motions[part.parent] if part.parent is not None else None
        tip_p, base_p = part.tip_point, part.base_point
        tip_s = _ref_point(s, tip_p, what=f"{label}: tip")
        base_s = _ref_point(s, base_p, what=f"{label}: base")
        keys: KeyEnds | None = None
        e_loc = e
        if end is not None:
            if part.parent is not None:
                # Pull the second key back into the parent's first-key frame.
                e_loc = pull_back(parts[part.parent], s, e, n)
            tip_i, base_i = int(tip_p), int(base_p)  # type: ignore[arg-type]
            keys = ((tip_s, base_s), (complex(e_loc[tip_i]), complex(e_loc[base_i])))
        mo = resolve_motion(part, parent, parts, out, j, m1, keys=keys, label=label)
        motions[k] = mo
        assert mo.tip is not None and mo.base is not None and mo.lam is not None
        if weights is not None:
            lam_part = np.broadcast_to(np.asarray(mo.lam, dtype=np.float64), (len(j),))[:, None]
            weights[:, lo:hi] = (1.0 - lam_part) * ws[lo:hi] + lam_part * we[lo:hi]
        pz, qz = mo.tip, mo.base
        if keep_size and keys is not None and len(mo.held) < 2:
            pz, qz = log_linear_size(pz, qz, keys, mo.lam, tip_held=mo.held == {"tip"})
        same = np.flatnonzero(pz == qz)
        if len(same):
            r = int(same[0])
            raise DrawingError(
                f"{label}: frame {j[r]:g}: the tip and base paths meet at "
                f"({pz[r].real:g}, {pz[r].imag:g}); the reference vector would vanish"
            )
        if end is None:
            ref = reference_vector(
                tip_s, base_s, key="the drawing", part=label, tip_name=tip_p, base_name=base_p
            )
            w = (pz - qz) / ref
            local = _affine_frames([w, qz - w * base_s], [s[lo:hi], None])
        else:
            local = _type1_z(
                s[lo:hi],
                e_loc[lo:hi],
                (s[tip_i], s[base_i]),
                (e_loc[tip_i], e_loc[base_i]),
                pz,
                qz,
                mo.lam,
                method=method,
                label=label,
                names=(f"point {tip_i}", f"point {base_i}"),
            )
        own = part_similarity(pz, qz, tip_s, base_s, label=label)
        if parent is not None:
            assert parent.to_world is not None
            a, b = parent.to_world
            local = a[:, None] * local + b[:, None]
            mo.to_world = compose(parent.to_world, own)
        else:
            mo.to_world = own
        if out is None and lo == 0 and hi == n:
            out = local
        else:
            if out is None:
                out = np.empty((len(j), n), dtype=np.complex128)
            out[:, lo:hi] = local
    assert out is not None
    return Frames(start, out, weights)
