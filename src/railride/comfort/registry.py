"""The registry of ride-comfort measures: one record per measure, read by every stage.

Each :class:`Measure` says what the value is (name, symbol, label, unit, standard and
clause, axis, weighting) and how it is computed, as a pair of forms:

* the **PSD form** — how a one-sided acceleration PSD G(f) [(m s⁻²)² Hz⁻¹] becomes the
  value (:meth:`Measure.from_psd`, vectorised over any leading axes, e.g. speeds and
  points);
* the **record form** — how a uniformly sampled acceleration record becomes the value
  (:meth:`Measure.from_record`, on a :class:`RecordQuantities` provided by
  :mod:`railride.timedomain.evaluate`).

Both forms share the measure's *formula*; they differ only in where its input comes from
(:data:`Kind`):

``"mean_square"``
    value = formula(ms) with ms the mean square of the weighted acceleration: ∫|W|²G df
    from a PSD (eq 68 of [1]); from a record, the mean square of the weighted signal
    (``record_input="filtered"``) or the weighted sum of the block-averaged periodogram
    (``record_input="periodogram"``, Sperling's spectral form).
``"window_p95"``
    the EN 12299 a_P95 [2]: 95 % quantile of the 5 s window RMS of the weighted
    acceleration, estimated from the PSD by :mod:`railride.comfort.window_quantile`, and
    from a record as the 95th percentile of its consecutive 5 s RMS values.
``"derived"``
    value = formula(values of ``sources``), the same in both domains (e.g.
    N_MVZ = 6·a_ZP95, written once in :func:`railride.comfort.measures.n_mvz_from_a_zp95`).

Canonical names
---------------
One name per quantity across every result, unit-suffixed like the CSV columns. Where
railride 0.1 used one name for two quantities or two names for one, the canonical name is
new and the old key is kept as an alias in the outputs that had it (:attr:`Measure.aliases`,
per result: ``"ride"`` for :class:`railride.pipeline.ride.RideComfort` / ``comfort --json``
/ the sweep CSV, ``"record"`` for ``evaluate --json``):

* ``a_wb_rms_m_s2`` (was ``a_w_rms_m_s2`` in ride results): a_w is the ISO 2631-1 symbol
  for the Wk-weighted value, and ``evaluate`` used ``a_w_m_s2`` for that one; naming the
  weighting removes the clash.
* ``a_w_iso2631_m_s2`` (was ``a_w_m_s2`` in record results): the ride results' name, which
  already says which a_w it is.
* ``n_mv_eq72`` (was ``n_mv`` in ride results): the paper's eq 72 Gaussian-quantile index;
  N_MV is also EN 12299's symbol for its three-axis index, so neither owns the bare name.
* ``n_mvz`` (was ``n_mv_en12299`` in ride results): EN 12299's own symbol N_MVZ for the
  vertical partial index 6·a_ZP95; ``n_mv_en12299`` read as the three-axis index.
* ``n_mv_xyz`` (was ``n_mv`` in record results): EN 12299's N_MV from three axes.

Public API
----------
:data:`MEASURES` (all records, in table order), :func:`measure` (look up by canonical
name or alias), :func:`ride_measures` (what the vertical frequency-domain pipeline
computes), :func:`record_measures` (what a record evaluation computes for given axes),
:data:`RIDE_SELECTORS` (the ``measures=`` options of ``ride_comfort``),
:func:`measures_help` (help text for the command line). A report table iterates
``for m in ride_measures(): m.name, m.label, m.unit, m.standard``.

Adding a standard
-----------------
Files touched: ``comfort/registry.py`` (one :class:`Measure`) and the file of its formula
— ``comfort/measures.py`` for a new formula of a mean square or of other measures, or
``comfort/weighting.py`` + ``comfort/weighting_constants.py`` for a new weighting (whose
digital form :mod:`railride.comfort.digital_weighting` then derives from the analog
sections). Give it a selector (an existing one, or a new name that then becomes a
``ride_comfort(measures=...)`` option) to have the vertical pipeline compute it. Nothing
else changes: ``ride_comfort`` and ``evaluate_acceleration`` loop over the registry, the
results hold their measures in a ``values`` mapping (so ``as_dict``, ``to_table``,
``to_csv``, the ``comfort --json``/``evaluate --json`` output and the sweep table gain
the new measure), and the command-line help is built from :func:`measures_help`. The
tests in ``tests/comfort/test_registry.py`` check the new record for completeness; add
a known-answer test of its formula. (The plain-text ``evaluate`` table and the 0.1 sweep
CSV keep their fixed 0.1 rows/columns, so they do not show it; the report's comfort
table shows it once it iterates :func:`ride_measures`.)

References
----------
.. [1] M. Dumitriu, "Dynamic response of a two-bogie railway vehicle to the track
   vertical irregularities. Part I: theoretical elements", J. Eng. Sci. Technol. Review
   8(4) (2015) 24-31.
.. [2] EN 12299:2009, "Railway applications - Ride comfort for passengers - Measurement
   and evaluation", CEN, 2009.
.. [3] E. Sperling and C. Betzhold, "Beitrag zur Beurteilung des Fahrkomforts in
   Schienenfahrzeugen", Glasers Annalen 80 (1956) 314-320.
.. [4] ISO 2631-1:1997, "Mechanical vibration and shock - Evaluation of human exposure to
   whole-body vibration - Part 1: General requirements", ISO, 1997.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Literal, Protocol

import numpy as np
from numpy.typing import ArrayLike

from railride import validation
from railride.comfort import measures as cm
from railride.comfort.spectral import check_psd_grid, trapezoid_weights
from railride.comfort.weighting import WeightingName, weighting_magnitude_squared

__all__ = [
    "MEASURES",
    "RIDE_SELECTORS",
    "Axis",
    "Kind",
    "Measure",
    "RecordInput",
    "RecordQuantities",
    "measure",
    "measures_help",
    "record_measures",
    "ride_measures",
]

Kind = Literal["mean_square", "window_p95", "derived"]
"""Where a measure's formula takes its input from (module notes)."""

Axis = Literal["z", "x", "y"]
"""Acceleration axis: vertical, longitudinal, lateral."""

RecordInput = Literal["filtered", "periodogram"]
"""How a record gives the weighted mean square: filtered signal or block periodogram."""


class RecordQuantities(Protocol):
    """What a record evaluation provides to the record forms (see timedomain.evaluate)."""

    def weighted_mean_square(self, axis: str, weighting: str | None) -> float:
        """Mean square of the (oversampled, filtered) weighted record [(m s⁻²)²]."""
        ...

    def periodogram_mean_square(self, axis: str, weighting: str) -> float:
        """Σ |W|²·G Δf over the 5 s block-averaged periodogram [(m s⁻²)²]."""
        ...

    def window_p95(self, axis: str, weighting: str) -> float:
        """95th percentile of the 5 s RMS values of the weighted record [m s⁻²]."""
        ...


def _identity(values: np.ndarray) -> np.ndarray:
    return values


@dataclass(frozen=True)
class Measure:
    """One ride-comfort measure and its two forms (module notes).

    Attributes
    ----------
    name : str
        Canonical key, unit-suffixed (``a_rms_m_s2``, ``n_mvz``, ...) [-].
    symbol : str
        Symbol as printed on the command line (ASCII), e.g. ``N_MVZ`` [-].
    label : str
        Label for tables and plots, e.g. "N_MVZ = 6·a_ZP95, EN 12299" [-].
    unit : str
        Unit in railride's notation, "m s⁻²" or "-" [-].
    standard : str
        Source and clause or equation [-].
    axis : {"z", "x", "y"}
        Acceleration axis.
    weighting : str or None
        Weighting name of :mod:`railride.comfort.weighting`; None for unweighted or derived.
    kind : {"mean_square", "window_p95", "derived"}
        Input of the formula (module notes).
    formula : callable
        Value from the mean square (``mean_square``), from the a_P95 (``window_p95``: the
        identity) or from the values of ``sources`` (``derived``); vectorised.
    sources : tuple of str
        Canonical names of the inputs of a derived measure.
    record_input : {"filtered", "periodogram"}
        For ``mean_square``: where the record's mean square comes from.
    psd_form, record_form : str
        The library functions that implement each form (documentation and tests).
    selectors : tuple of str
        The ``ride_comfort(measures=...)`` options that compute it; empty when the vertical
        pipeline does not (x and y axes).
    aliases : mapping of str to str
        Old key per result (``"ride"``, ``"record"``) kept for backward compatibility.
    ascii_summary : str
        One-line description for the plain-text command-line output [-].
    """

    name: str
    symbol: str
    label: str
    unit: str
    standard: str
    axis: Axis
    weighting: WeightingName | None
    kind: Kind
    formula: Callable[..., np.ndarray]
    psd_form: str
    record_form: str
    sources: tuple[str, ...] = ()
    record_input: RecordInput = "filtered"
    selectors: tuple[str, ...] = ()
    aliases: Mapping[str, str] = field(default_factory=dict)
    ascii_summary: str = ""

    @property
    def ascii_unit(self) -> str:
        """The unit as the plain-text command line prints it ("m/s^2" or "-")."""
        return "m/s^2" if self.unit == "m s⁻²" else self.unit

    def key(self, result: str) -> str:
        """Key of this measure in the legacy layout of ``result`` ("ride" or "record")."""
        return self.aliases.get(result, self.name)

    def from_mean_square(self, mean_square: ArrayLike) -> np.ndarray:
        """The value from the weighted mean square (``kind == "mean_square"`` only).

        Parameters
        ----------
        mean_square : array_like
            Mean square of the weighted acceleration, any shape [(m s⁻²)²].

        Returns
        -------
        numpy.ndarray
            The value, same shape [unit of the measure].
        """
        if self.kind != "mean_square":
            raise validation.error(f"kind of measure {self.name!r}", self.kind,
                                   "a 'mean_square' measure")
        return self.formula(np.asarray(mean_square, dtype=float))

    def from_psd(self, frequency_hz: ArrayLike, psd: ArrayLike) -> np.ndarray:
        """PSD form: the value from a one-sided acceleration PSD of this measure's axis.

        Parameters
        ----------
        frequency_hz : array_like
            Ascending grid, shape (n_freq,) [Hz].
        psd : array_like
            One-sided acceleration PSD, shape (..., n_freq) [(m s⁻²)² Hz⁻¹].

        Returns
        -------
        numpy.ndarray
            The value, shape (...) [unit of the measure].
        """
        if self.kind == "derived":
            return self.formula(*(measure(s).from_psd(frequency_hz, psd) for s in self.sources))
        f, g = check_psd_grid(frequency_hz, psd)
        if self.weighting is not None:
            g = g * weighting_magnitude_squared(self.weighting, f)
        if self.kind == "window_p95":
            return self.from_weighted_psd(f, g)
        return self.formula(g @ trapezoid_weights(f))

    def from_weighted_psd(self, frequency_hz: ArrayLike, weighted_psd: ArrayLike) -> np.ndarray:
        """PSD form of a ``window_p95`` measure on an already weighted PSD.

        Parameters
        ----------
        frequency_hz : array_like
            Ascending grid, shape (n_freq,) [Hz].
        weighted_psd : array_like
            |W|²·G with W this measure's weighting, shape (..., n_freq) [(m s⁻²)² Hz⁻¹].

        Returns
        -------
        numpy.ndarray
            The value, shape (...) [m s⁻²].
        """
        if self.kind != "window_p95":
            raise validation.error(f"kind of measure {self.name!r}", self.kind,
                                   "a 'window_p95' measure")
        return self.formula(cm.window_rms_p95(frequency_hz, weighted_psd, None))

    def from_record(self, record: RecordQuantities,
                    values: Mapping[str, float | None] | None = None) -> float:
        """Record form: the value from a record evaluation's quantities.

        Parameters
        ----------
        record : RecordQuantities
            Weighted mean squares and window percentiles of the record.
        values : mapping of str to float or None, optional
            Values already computed (the sources of a derived measure); None = not yet.

        Returns
        -------
        float
            The value [unit of the measure].
        """
        if self.kind == "derived":
            known = dict(values or {})
            args = [known[s] if known.get(s) is not None
                    else measure(s).from_record(record, known) for s in self.sources]
            return float(self.formula(*args))
        if self.kind == "window_p95":
            return float(self.formula(record.window_p95(self.axis, str(self.weighting))))
        if self.record_input == "periodogram":
            ms = record.periodogram_mean_square(self.axis, str(self.weighting))
        else:
            ms = record.weighted_mean_square(self.axis, self.weighting)
        return float(self.formula(np.asarray(ms, dtype=float)))


def _p95_form(axis: str) -> tuple[str, str]:
    return ("railride.comfort.measures.window_rms_p95",
            f"railride.timedomain.evaluate.p95_of_windows (axis {axis})")


MEASURES: tuple[Measure, ...] = (
    Measure(
        name="a_rms_m_s2", symbol="a_rms", label="RMS acceleration, eq 68", unit="m s⁻²",
        standard="Dumitriu 2015, eq 68", axis="z", weighting=None, kind="mean_square",
        formula=np.sqrt, selectors=("a_rms",), ascii_summary="RMS, unweighted",
        psd_form="railride.comfort.measures.weighted_rms (weighting None)",
        record_form="RMS of the record"),
    Measure(
        name="a_wb_rms_m_s2", symbol="a_wb", label="Wa·Wb-weighted RMS (EN 12299 Wb), "
        "eqs 70-71", unit="m s⁻²", standard="Dumitriu 2015, eqs 68, 70-71 (EN 12299 Wb)",
        axis="z", weighting="wb", kind="mean_square", formula=np.sqrt,
        selectors=("n_mv", "n_mv_en12299"), aliases={"ride": "a_w_rms_m_s2"},
        ascii_summary="Wb-weighted RMS",
        psd_form="railride.comfort.measures.weighted_rms (weighting 'wb')",
        record_form="RMS of the Wb-filtered record (railride.timedomain.evaluate.weight_signal)"),
    Measure(
        name="n_mv_eq72", symbol="N_MV_eq72", label="N_MV, paper eq 72 (6·1.645·a_w)",
        unit="-", standard="Dumitriu 2015, eq 72", axis="z", weighting=None,
        kind="derived", sources=("a_wb_rms_m_s2",), formula=cm.nmv_gaussian_quantile,
        selectors=("n_mv",), aliases={"ride": "n_mv"},
        ascii_summary="paper eq 72, 6*1.645*a_wb",
        psd_form="railride.comfort.measures.nmv_gaussian_quantile of a_wb_rms_m_s2",
        record_form="railride.comfort.measures.nmv_gaussian_quantile of a_wb_rms_m_s2"),
    Measure(
        name="a_zp95_m_s2", symbol="a_ZP95", label="95th percentile of 5 s RMS, EN 12299",
        unit="m s⁻²", standard="EN 12299:2009, clause 5.2 (Wb)", axis="z", weighting="wb",
        kind="window_p95", formula=_identity, selectors=("n_mv_en12299",),
        ascii_summary="95th pct of 5 s RMS, Wb",
        psd_form=_p95_form("z")[0], record_form=_p95_form("z")[1]),
    Measure(
        name="n_mvz", symbol="N_MVZ", label="N_MVZ = 6·a_ZP95, EN 12299 standard method",
        unit="-", standard="EN 12299:2009, clause 5.2", axis="z", weighting=None,
        kind="derived", sources=("a_zp95_m_s2",), formula=cm.n_mvz_from_a_zp95,
        selectors=("n_mv_en12299",), aliases={"ride": "n_mv_en12299"},
        ascii_summary="EN 12299 6*a_ZP95",
        psd_form="railride.comfort.measures.n_mvz_from_a_zp95 of a_zp95_m_s2",
        record_form="railride.comfort.measures.n_mvz_from_a_zp95 of a_zp95_m_s2"),
    Measure(
        name="a_xp95_m_s2", symbol="a_XP95", label="95th percentile of 5 s RMS, x, EN 12299",
        unit="m s⁻²", standard="EN 12299:2009, clause 5.2 (Wd)", axis="x", weighting="wd",
        kind="window_p95", formula=_identity, ascii_summary="95th pct of 5 s RMS, Wd",
        psd_form=_p95_form("x")[0], record_form=_p95_form("x")[1]),
    Measure(
        name="a_yp95_m_s2", symbol="a_YP95", label="95th percentile of 5 s RMS, y, EN 12299",
        unit="m s⁻²", standard="EN 12299:2009, clause 5.2 (Wd)", axis="y", weighting="wd",
        kind="window_p95", formula=_identity, ascii_summary="95th pct of 5 s RMS, Wd",
        psd_form=_p95_form("y")[0], record_form=_p95_form("y")[1]),
    Measure(
        name="n_mv_xyz", symbol="N_MV", label="N_MV = 6·√(a_XP95² + a_YP95² + a_ZP95²), "
        "EN 12299", unit="-", standard="EN 12299:2009, clause 5.2", axis="z", weighting=None,
        kind="derived", sources=("a_xp95_m_s2", "a_yp95_m_s2", "a_zp95_m_s2"),
        formula=cm.n_mv_from_p95, aliases={"record": "n_mv"},
        ascii_summary="EN 12299 6*sqrt(aXP95^2+aYP95^2+aZP95^2)",
        psd_form="railride.comfort.measures.n_mv_from_p95 (mean_comfort_standard)",
        record_form="railride.comfort.measures.n_mv_from_p95"),
    Measure(
        name="wz", symbol="Wz", label="Sperling's Wz, vertical", unit="-",
        standard="Sperling 1956, spectral form", axis="z", weighting="sperling_vertical",
        kind="mean_square", formula=cm.sperling_from_weighted_mean_square,
        record_input="periodogram", selectors=("wz",), ascii_summary="Sperling, vertical",
        psd_form="railride.comfort.measures.sperling_index (vertical)",
        record_form="railride.timedomain.evaluate.sperling_time_domain (vertical)"),
    Measure(
        name="wz_lateral", symbol="Wz_y", label="Sperling's Wz, lateral", unit="-",
        standard="Sperling 1956, spectral form", axis="y", weighting="sperling_lateral",
        kind="mean_square", formula=cm.sperling_from_weighted_mean_square,
        record_input="periodogram", ascii_summary="Sperling, lateral",
        psd_form="railride.comfort.measures.sperling_index (lateral)",
        record_form="railride.timedomain.evaluate.sperling_time_domain (lateral)"),
    Measure(
        name="a_w_iso2631_m_s2", symbol="a_w", label="ISO 2631-1 Wk-weighted RMS",
        unit="m s⁻²", standard="ISO 2631-1:1997, clause 6.4.2 (Wk)", axis="z", weighting="wk",
        kind="mean_square", formula=np.sqrt, selectors=("a_w_iso2631",),
        aliases={"record": "a_w_m_s2"}, ascii_summary="ISO 2631-1 Wk RMS",
        psd_form="railride.comfort.measures.iso2631_weighted_rms",
        record_form="RMS of the Wk-filtered record (railride.timedomain.evaluate.weight_signal)"),
)
"""Every measure, in table order (sources before the measures derived from them)."""

_BY_NAME: dict[str, Measure] = {m.name: m for m in MEASURES}
_BY_ALIAS: dict[str, Measure] = {a: m for m in MEASURES for a in m.aliases.values()
                                 if a not in _BY_NAME}

RIDE_SELECTORS: tuple[str, ...] = tuple(dict.fromkeys(s for m in MEASURES for s in m.selectors))
"""Options of ``ride_comfort(measures=...)``, each computing the measures that list it."""


def measure(name: str, result: str | None = None) -> Measure:
    """The measure of canonical ``name``, or of a legacy key of ``result``.

    Parameters
    ----------
    name : str
        Canonical name (:data:`MEASURES`) or an alias, e.g. ``"n_mv_en12299"``.
    result : {"ride", "record"}, optional
        The result whose legacy key ``name`` is; needed for ``"n_mv"``, which means the
        paper's eq 72 in ride results and EN 12299's three-axis N_MV in record results.

    Returns
    -------
    Measure

    Raises
    ------
    ParameterError
        For an unknown name (the message lists the canonical names).
    """
    if result is not None:
        for m in MEASURES:
            if m.aliases.get(result) == name:
                return m
    if name in _BY_NAME:
        return _BY_NAME[name]
    if name in _BY_ALIAS:
        return _BY_ALIAS[name]
    raise validation.error("measure", name, "one of " + ", ".join(_BY_NAME))


def ride_measures(selectors: tuple[str, ...] | list[str] | None = None) -> tuple[Measure, ...]:
    """Measures the vertical frequency-domain pipeline computes, in table order.

    Parameters
    ----------
    selectors : sequence of str, optional
        Subset of :data:`RIDE_SELECTORS`; all when omitted.

    Returns
    -------
    tuple of Measure
    """
    chosen = set(RIDE_SELECTORS if selectors is None else selectors)
    return tuple(m for m in MEASURES if chosen & set(m.selectors))


def record_measures(axes: tuple[str, ...] = ("z",)) -> tuple[Measure, ...]:
    """Measures a record evaluation computes given the axes recorded, in table order.

    Parameters
    ----------
    axes : tuple of str
        Axes present: ("z",) or ("z", "x", "y").

    Returns
    -------
    tuple of Measure
        Those whose axis and whose sources' axes are all present.
    """
    def available(m: Measure) -> bool:
        return m.axis in axes and all(available(measure(s)) for s in m.sources)

    return tuple(m for m in MEASURES if available(m))


def measures_help(measures: tuple[Measure, ...] = MEASURES, result: str | None = None) -> str:
    """Plain-text list of measures for command-line help: ``name [unit]: label (standard)``.

    Parameters
    ----------
    measures : tuple of Measure, optional
        Which measures to list; all by default.
    result : {"ride", "record"}, optional
        List each measure under its key in that result's 0.1 layout (:meth:`Measure.key`),
        as the commands that write the 0.1 columns name them; canonical names by default.

    Returns
    -------
    str
        One measure per line.
    """
    return "\n".join(f"{m.name if result is None else m.key(result)} [{m.ascii_unit}]: "
                     f"{m.label} ({m.standard})" for m in measures)
