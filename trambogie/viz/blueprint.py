"""Default Rerun viewer layouts and the entity paths they show.

The first look answers "is it vibrating, at what frequency, where on the characteristic":
the 3D scene (detailed runs) beside the ẏ_Rc plot with the minimal model's predictions,
the creep characteristic with the exploited range and the moving operating point, the
Welch spectrum, a text summary, and tabs with creepages, creep and normal forces, angles
of attack and axle bending.

Entity paths (shared with :mod:`trambogie.viz.rerun_log`)
--------------------------------------------------------
``world/...`` 3D scene; ``plots/<quantity>/...`` time series; ``characteristic/...`` and
``spectrum/...`` 2D curves; ``summary`` a markdown text document.

What the viewer would otherwise guess badly is fixed here (checked in rerun 0.41's web
viewer, ``docs/viewing-results.md``): the active timeline is ``sim_time`` (not the
alphabetically first ``step``), every time-series view shows the whole record (the
default is a window of the last few samples) except the second ẏ_Rc view, a window of a
few periods around the time cursor that follows scrubbing, the 2D views open on the bounds of their
curves (:class:`ViewHints`, computed from the run), and the 3D camera starts a few metres
behind and beside the bogie frame instead of framing the whole track.  The blueprint and
selection panels start collapsed, the time panel collapsed to its scrub bar, so the views
get the window.
"""

from __future__ import annotations

from dataclasses import dataclass

import rerun.blueprint as rrb

WORLD = "world"
VRC = "plots/vRc"
CHARACTERISTIC = "characteristic"
SPECTRUM = "spectrum"
SUMMARY = "summary"
FOLLOW = "world/bodies/bogie1.frame"  # the 3D camera follows the (leading) bogie frame
TIMELINE = "sim_time"
# The camera's start relative to the bogie frame [m] (global axes, z up; the viewer keeps
# this offset while it tracks the frame): behind, to the right and above, about 8.5 m away,
# so the bogie, both rails and the car body's outline are in view.
EYE_OFFSET = (-5.0, -6.0, 3.2)

DEFAULT_CURSOR_WINDOW = 0.1  # s: five periods at 50 Hz

Bounds2D = tuple[tuple[float, float], tuple[float, float]]  # ((x_min, x_max), (y_min, y_max))


@dataclass(frozen=True)
class ViewHints:
    """Run-dependent start settings of the views (all optional).

    characteristic, spectrum : visible bounds of the 2D views, in their logged coordinates.
    frame_start : the bogie frame's position at t[0] [m] (the 3D camera starts at
        ``frame_start + EYE_OFFSET`` looking at it).
    cursor_window : half width [s] of the ẏ_Rc view around the time cursor (a few periods
        of the oscillation, so its wave form shows; the whole-record view packs a 50 Hz
        oscillation into a band).
    follow : entity path the 3D camera tracks (the leading bogie's frame).
    """

    characteristic: Bounds2D | None = None
    spectrum: Bounds2D | None = None
    frame_start: tuple[float, float, float] | None = None
    cursor_window: float = DEFAULT_CURSOR_WINDOW
    follow: str = FOLLOW


def _bounds(b: Bounds2D | None) -> rrb.VisualBounds2D | None:
    return None if b is None else rrb.VisualBounds2D(x_range=b[0], y_range=b[1])


def _whole_record() -> rrb.TimeAxis:
    everything = rrb.TimeRange(start=rrb.TimeRangeBoundary.infinite(),
                               end=rrb.TimeRangeBoundary.infinite())
    return rrb.TimeAxis(view_range=everything)


def _around_cursor(half_width: float) -> rrb.TimeAxis:
    window = rrb.TimeRange(start=rrb.TimeRangeBoundary.cursor_relative(seconds=-half_width),
                           end=rrb.TimeRangeBoundary.cursor_relative(seconds=half_width))
    return rrb.TimeAxis(view_range=window)


def _series(origin: str, name: str) -> rrb.TimeSeriesView:
    return rrb.TimeSeriesView(origin=origin, name=name, axis_x=_whole_record())


def _vrc_row(name: str, hints: ViewHints) -> rrb.Horizontal:
    """ẏ_Rc over the whole record, and over a few periods around the time cursor."""
    zoom = rrb.TimeSeriesView(origin=VRC, name=f"around the cursor (±{hints.cursor_window:.2g} s)",
                              axis_x=_around_cursor(hints.cursor_window),
                              plot_legend=rrb.PlotLegend(visible=False))
    return rrb.Horizontal(_series(VRC, name), zoom, column_shares=[3, 2])


def _panels() -> tuple:
    return (rrb.BlueprintPanel(state="collapsed"), rrb.SelectionPanel(state="collapsed"),
            rrb.TimePanel(state="collapsed", timeline=TIMELINE))


def _eye(hints: ViewHints) -> rrb.EyeControls3D:
    if hints.frame_start is None:
        return rrb.EyeControls3D(tracking_entity=hints.follow)
    target = tuple(float(v) for v in hints.frame_start)
    position = tuple(t + o for t, o in zip(target, EYE_OFFSET, strict=True))
    return rrb.EyeControls3D(position=position, look_target=target, eye_up=(0.0, 0.0, 1.0),
                             tracking_entity=hints.follow)

# (entity path, tab title) of the time-series tabs
POLYGON = "plots/polygon_orders"  # order spectrum of the inner leading rim's wear
DETAILED_TABS = (
    ("plots/creepage", "lateral creepage"),
    ("plots/creep_force", "lateral creep force [N]"),
    ("plots/normal_force", "normal force [N]"),
    ("plots/aoa", "angle of attack [rad]"),
    ("plots/bending", "axle bending [m]"),
    ("plots/yq", "Y/Q per wheel and its Nadal limit"),
    ("plots/guiding_force", "guiding force ΣY of each wheelset on the track [N]"),
    ("plots/tgamma", "wear number Tγ per contact [N]"),
)
MINIMAL_TABS = (
    ("plots/creepage", "lateral creepage ν_y"),
    ("plots/creep_force", "creep force F_y [N]"),
    ("plots/displacement", "y_A, y_R [m]"),
    ("plots/velocity", "ẏ_A, ẏ_R [m/s]"),
)


def _right_column(tabs: tuple[tuple[str, str], ...], vrc_name: str,
                  hints: ViewHints) -> rrb.Vertical:
    return rrb.Vertical(
        _vrc_row(vrc_name, hints),
        rrb.Horizontal(
            rrb.Spatial2DView(origin=CHARACTERISTIC,
                              name="creep characteristic: 100 ν [%] vs 10 F_y/F_N",
                              visual_bounds=_bounds(hints.characteristic)),
            rrb.Spatial2DView(origin=SPECTRUM, name="Welch spectrum of ẏ_Rc: f [Hz]",
                              visual_bounds=_bounds(hints.spectrum)),
        ),
        rrb.Tabs(*(_series(path, name) for path, name in tabs),
                 *([rrb.BarChartView(origin=POLYGON, name="rim polygon: wear per pass by order")]
                   if tabs is DETAILED_TABS else [])),
        row_shares=[3, 3, 3],
    )


def detailed_blueprint(hints: ViewHints | None = None) -> rrb.Blueprint:
    """3D scene and summary on the left, plots on the right."""
    hints = hints or ViewHints()
    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Vertical(
                rrb.Spatial3DView(origin=WORLD, name="bogie in the curve", eye_controls=_eye(hints)),
                rrb.TextDocumentView(origin=SUMMARY, name="summary"),
                row_shares=[3, 1],
            ),
            _right_column(DETAILED_TABS, "ẏ_Rc of the inner leading wheel [m/s]", hints),
            column_shares=[1, 1],
        ),
        *_panels(),
        collapse_panels=False,
    )


def minimal_blueprint(hints: ViewHints | None = None) -> rrb.Blueprint:
    """Summary and displacements on the left, the oscillation's plots on the right."""
    hints = hints or ViewHints()
    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Vertical(
                rrb.TextDocumentView(origin=SUMMARY, name="summary"),
                _series("plots/displacement", "y_A, y_R [m]"),
                row_shares=[1, 2],
            ),
            _right_column(MINIMAL_TABS, "ẏ_R of the inner wheel rim [m/s]", hints),
            column_shares=[1, 2],
        ),
        *_panels(),
        collapse_panels=False,
    )
