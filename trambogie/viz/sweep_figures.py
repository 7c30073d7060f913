"""Figures of a sweep's results directory (``trambogie sweep``, :mod:`trambogie.sweep`).

Reads ``OUT/manifest.json`` and ``OUT/results.parquet`` (pyarrow) only and writes PNGs:

- ``curving_map.png`` (kinds ``curving``, ``self_excitation``, ``time_check`` over radius and
  speed): the steady curving of the two-axle bogie in the manner of the paper's Fig. 2 -
  (a) the leading wheelset's angle of attack |γ| against R (log) on lines of constant
  speed, dashed beyond the lateral-acceleration limit ``LATERAL_LIMIT`` (v²/R, no cant in a
  tram curve), the limit itself as a line (|γ| interpolated in speed at v = sqrt(0.65 R)),
  the adhesion level ν_yc of the creep characteristic (Table 1: F_N/k_3 = 0.006; the inner
  wheel's lateral creepage is about |γ|, so above it the inner wheel slides beyond the
  creep force peak), the rigid bogie's geometric angle a/R (a = half the wheelbase), and the
  contact condition of every point by its marker (free; outer leading wheel on its flange;
  diagonal = and the trailing inner wheel on its flange, the constrained position of a
  rigid bogie; guard lip = a flange back on a grooved rail's guard lip);
  (b) the same contact conditions as regions of the (R, v) plane with contours of |γ| and
  the limit, the region beyond it shaded; (c) the inner leading wheel's operating points on
  its creep characteristic, |F_y|/N against its lateral creepage.
- ``self_excitation_map.png`` (``self_excitation``, ``time_check``; any two axes): the growth
  rate Re λ of the least-damped mode 20-200 Hz with its zero contour (black), the minimal
  model's at the same operating points (red dashed: its own Polach gradient; orange dotted:
  the detailed contact's effective gradient), and the frequency with the polygon order (24)
  it implies.
- ``time_checks.png`` (``time_check``): simulated against linearised growth rate per point.
- ``minimal_map.png`` (``minimal_linear``, two axes): growth rate with its zero contour.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np
import pyarrow.parquet as pq
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.colors import ListedColormap, TwoSlopeNorm
from matplotlib.figure import Figure
from matplotlib.ticker import NullFormatter, ScalarFormatter

DPI = 120
LATERAL_LIMIT = 0.65  # m/s², unbalanced lateral acceleration limit of the issue / paper
NU_YC_TABLE1 = 0.006  # critical creepage F_N/k_3 of Table 1
REGIMES = ("free", "leading flange", "diagonal", "chord")
REGIME_COLOURS = ("#e5f5e0", "#9ecae1", "#fdae6b", "#bcbddc")
REGIME_MARKERS = {"free": "o", "leading flange": "o", "diagonal": "s", "chord": "D"}
KMH = 3.6
# the regimes as the paper's Fig. 2 names them: "constrained curving" is the diagonal
# position, the bogie wedged between the outer leading and the inner trailing flange
REGIME_LABELS = {"free": "free curving (no flange contact)",
                 "leading flange": "outer leading flange contact",
                 "diagonal": "constrained curving (diagonal: + inner trailing flange)",
                 "chord": "chord (outer leading + outer trailing flange)"}


class SweepTable:
    """The ok rows of a results table as numpy columns, with the manifest's axes."""

    def __init__(self, out_dir: str | Path) -> None:
        out_dir = Path(out_dir)
        manifest_path, results = out_dir / "manifest.json", out_dir / "results.parquet"
        if not manifest_path.is_file() or not results.is_file():
            from trambogie.errors import UserError
            raise UserError(f"{out_dir}: not a sweep results directory (no manifest.json and "
                            "results.parquet)")
        self.manifest = json.loads(manifest_path.read_text())
        table = pq.read_table(results)
        rows = [r for r in table.to_pylist() if r.get("status") == "ok"]
        self.all_rows = table.num_rows
        self.rows = rows
        self.kind = self.manifest["kind"]
        self.axes = [a for a in self.manifest["sweep"]["axes"] if len(a["values"]) > 1]

    def __len__(self) -> int:
        return len(self.rows)

    def has(self, name: str) -> bool:
        return bool(self.rows) and name in self.rows[0]

    def col(self, name: str) -> np.ndarray:
        values = [r.get(name) for r in self.rows]
        if values and isinstance(next((v for v in values if v is not None), 0.0), str):
            return np.array(values, dtype=object)
        return np.array([np.nan if v is None else v for v in values], dtype=float)

    def grid(self, x: str, y: str, name: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(x values, y values, Z[len(y), len(x)]) of column ``name`` (NaN where absent)."""
        xs, ys = np.unique(self.col(x)), np.unique(self.col(y))
        Z = np.full((ys.size, xs.size), np.nan)
        for xi, yi, zi in zip(self.col(x), self.col(y), self.col(name), strict=True):
            Z[np.searchsorted(ys, yi), np.searchsorted(xs, xi)] = zi
        return xs, ys, Z

    def scale(self, name: str) -> str:
        for axis in self.manifest["sweep"]["axes"]:
            if axis["name"] == name:
                return axis.get("scale", "linear")
        return "linear"


def write_sweep_figures(out_dir: str | Path, fig_dir: str | Path) -> list[Path]:
    """Write the figures the results in ``out_dir`` support into ``fig_dir``."""
    table = SweepTable(out_dir)
    fig_dir = Path(fig_dir)
    fig_dir.mkdir(parents=True, exist_ok=True)
    figures: dict[str, Figure] = {}
    if not len(table):
        return []
    axes = {a["name"] for a in table.axes}
    if (table.has("aoa_leading") and table.has("speed") and "radius" in axes
            and len(axes) >= 2):  # a map over radius and speed, not a few listed curves
        figures["curving_map.png"] = figure_curving(table)
    if table.has("growth_rate_per_s") and len(table.axes) >= 1:
        if table.kind == "minimal_linear":
            figures["minimal_map.png"] = figure_growth(table, minimal=False)
        else:
            figures["self_excitation_map.png"] = figure_growth(table, minimal=True)
    if table.has("sim_growth_rate_per_s"):
        figures["time_checks.png"] = figure_time_checks(table)
    written = []
    for name, fig in figures.items():
        FigureCanvasAgg(fig)
        path = fig_dir / name
        fig.savefig(path, dpi=DPI)
        written.append(path)
    return written


# ---- Fig. 2: steady curving --------------------------------------------------------------
def _regime_base(regime: Any) -> str:
    return str(regime).replace(" + guard lip", "")


EXTRAPOLATE = 0.15  # the limit line may extend the two fastest points this far in speed


def _limit_line(table: SweepTable, value: str) -> tuple[np.ndarray, np.ndarray]:
    """``value`` interpolated in speed at the lateral-acceleration limit, per radius
    (linearly; up to ``EXTRAPOLATE`` beyond the fastest point from the two fastest, where
    the grid's speeds stop short of the limit)."""
    R, v, z = table.col("radius"), table.col("speed"), table.col(value)
    radii, out = [], []
    for r in np.unique(R):
        sel = (R == r) & np.isfinite(z)
        vs, first = np.unique(v[sel], return_index=True)  # one value per speed
        zs = z[sel][first]
        vlim = math.sqrt(LATERAL_LIMIT * r)
        if vs.size < 2 or not vs[0] <= vlim <= vs[-1] * (1.0 + EXTRAPOLATE):
            continue
        if vlim <= vs[-1]:
            out.append(float(np.interp(vlim, vs, zs)))
        else:
            slope = (zs[-1] - zs[-2]) / (vs[-1] - vs[-2])
            out.append(float(zs[-1] + slope * (vlim - vs[-1])))
        radii.append(r)
    return np.array(radii), np.array(out)


def creep_peak(table: SweepTable) -> tuple[float, float] | None:
    """(|η|, |F_y|/N) where the inner leading wheel's force ratio peaks on the slowest line
    of constant speed: the adhesion limit of the detailed contact traced by the map."""
    if not (table.has("inner_creepage_lateral") and table.has("inner_creep_force_lateral")):
        return None
    v = table.col("speed")
    sel = v == np.nanmin(v)
    eta = np.abs(table.col("inner_creepage_lateral"))[sel]
    ratio = (np.abs(table.col("inner_creep_force_lateral")) / table.col("inner_normal_force"))[sel]
    if eta.size < 3 or not np.isfinite(ratio).any():
        return None
    k = int(np.nanargmax(ratio))
    return (float(eta[k]), float(ratio[k])) if 0 < k < eta.size - 1 else None


def draw_aoa_against_radius(ax, table: SweepTable) -> None:
    """Panel (a) of the curving figure (module docstring)."""
    R, v = table.col("radius"), table.col("speed")
    aoa = np.abs(table.col("aoa_leading")) * 1e3
    regime = table.col("curving_regime")
    speeds = np.unique(v)
    cmap = _speed_colours(speeds.size)
    for k, speed in enumerate(speeds):
        sel = np.flatnonzero(v == speed)
        sel = sel[np.argsort(R[sel])]
        ok = speed**2 / R[sel] <= LATERAL_LIMIT * (1 + 1e-9)
        colour = cmap[k]
        ax.plot(R[sel][ok], aoa[sel][ok], "-", color=colour, lw=1.2,
                label=f"{speed * KMH:.0f} km/h")
        if (~ok).any():
            first = max(int(np.argmax(~ok)) - 1, 0)
            ax.plot(R[sel][first:], aoa[sel][first:], "--", color=colour, lw=0.9)
        for i in sel:
            base = _regime_base(regime[i])
            filled = base != "free"
            ax.plot(R[i], aoa[i], REGIME_MARKERS.get(base, "x"), ms=4.5, color=colour,
                    mfc=colour if filled else "white",
                    mec="k" if "guard lip" in str(regime[i]) else colour)
    _regime_bands(ax, R, v, regime)
    rl, al = _limit_line(table, "aoa_leading")
    if rl.size:
        ax.plot(rl, np.abs(al) * 1e3, "k-", lw=2.4, label=f"{LATERAL_LIMIT} m/s² limit")
    ax.axhline(NU_YC_TABLE1 * 1e3, color="tab:red", ls="-.", lw=1.2,
               label="adhesion level ν_yc (Table 1)")
    peak = creep_peak(table)
    if peak is not None:
        ax.axhline(peak[0] * 1e3, color="tab:red", ls="--", lw=1.0,
                   label="creep force peak, detailed contact")
    if table.has("wheelbase_m"):
        rr = np.geomspace(R.min(), R.max(), 100)
        a = 0.5 * float(np.nanmean(table.col("wheelbase_m")))
        ax.plot(rr, a / rr * 1e3, ":", color="0.3", lw=1.2, label="rigid bogie a/R")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("curve radius R [m]")
    ax.set_ylabel("|angle of attack| leading wheelset [mrad]")
    ax.set_title("(a) angle of attack; markers: ○ free, ● outer leading flange,\n"
                 "■ constrained (diagonal), ◆ chord; black edge: inner flange back on the "
                 "guard lip; dashed: beyond 0.65 m/s²", fontsize=9)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=6.5, ncol=3, loc="lower left", framealpha=0.85)


def _regime_bands(ax, R: np.ndarray, v: np.ndarray, regime: np.ndarray) -> None:
    """Shade the radius ranges of each contact condition behind panel (a), as the regions of
    the paper's Fig. 2: the regime at the slowest speed of each radius (the quasi-static
    limit), band edges half-way (geometrically) between neighbouring radii."""
    radii = np.unique(R)
    if radii.size < 2:
        return
    slow = [_regime_base(regime[np.flatnonzero(R == r)[np.argmin(v[R == r])]]) for r in radii]
    edges = np.concatenate([[radii[0]], np.sqrt(radii[1:] * radii[:-1]), [radii[-1]]])
    labelled = set()
    for k, name in enumerate(slow):
        if name not in REGIMES:
            continue
        colour = REGIME_COLOURS[REGIMES.index(name)]
        ax.axvspan(edges[k], edges[k + 1], color=colour, alpha=0.45, lw=0, zorder=0,
                   label=None if name in labelled else REGIME_LABELS[name])
        labelled.add(name)


def _speed_colours(n: int) -> list:
    from matplotlib import colormaps
    cmap = colormaps["viridis"]
    return [cmap(x) for x in np.linspace(0.0, 0.9, max(n, 1))]


def draw_regime_plane(ax, table: SweepTable) -> None:
    """Panel (b): contact conditions as regions of the (R, v) plane."""
    codes = {name: k for k, name in enumerate(REGIMES)}
    R, v = table.col("radius"), table.col("speed")
    regime = table.col("curving_regime")
    lip = np.array(["guard lip" in str(r) for r in regime])
    code = np.array([codes.get(_regime_base(r), np.nan) for r in regime], dtype=float)
    xs, ys = np.unique(R), np.unique(v)
    Z = np.full((ys.size, xs.size), np.nan)
    for r, s, c in zip(R, v, code, strict=True):
        Z[np.searchsorted(ys, s), np.searchsorted(xs, r)] = c
    if xs.size >= 2 and ys.size >= 2:
        ax.pcolormesh(xs, ys * KMH, np.ma.masked_invalid(Z), shading="nearest",
                      cmap=ListedColormap(REGIME_COLOURS), vmin=-0.5, vmax=len(REGIMES) - 0.5)
        xg, yg, A = table.grid("radius", "speed", "aoa_leading")
        cs = ax.contour(xg, yg * KMH, np.abs(A) * 1e3, levels=[1, 2, 5, 10, 20, 40, 60],
                        colors="k", linewidths=0.7)
        ax.clabel(cs, fmt="%g mrad", fontsize=7)
    else:
        ax.scatter(R, v * KMH, c=[REGIME_COLOURS[int(c)] if np.isfinite(c) else "w" for c in code],
                   s=60, edgecolors="k")
    if lip.any():
        ax.plot(R[lip], v[lip] * KMH, "k^", ms=5, mfc="none", label="guard lip contact")
    rr = np.geomspace(R.min(), R.max(), 100)
    vl = np.sqrt(LATERAL_LIMIT * rr) * KMH
    ax.plot(rr, vl, "k-", lw=2.2, label=f"{LATERAL_LIMIT} m/s²")
    ax.fill_between(rr, vl, max(v.max() * KMH, vl.max()) * 1.05, facecolor="none",
                    edgecolor="0.4", hatch="///", lw=0, label="beyond the limit")
    for k, name in enumerate(REGIMES):
        if np.any(code == k):
            ax.plot([], [], "s", color=REGIME_COLOURS[k], ms=8, label=REGIME_LABELS[name])
    ax.set_xscale("log")
    if table.scale("speed") == "log":
        ax.set_yscale("log")
    ax.set_xlabel("curve radius R [m]")
    ax.set_ylabel("speed [km/h]")
    ax.set_title("(b) contact condition, |angle of attack| contours", fontsize=9)
    ax.legend(fontsize=7, loc="upper left")


def draw_creep_operating_points(ax, table: SweepTable) -> None:
    """Panel (c): the inner leading wheel on its creep characteristic."""
    eta = np.abs(table.col("inner_creepage_lateral"))
    ratio = np.abs(table.col("inner_creep_force_lateral")) / table.col("inner_normal_force")
    sc = ax.scatter(eta * 1e3, ratio, c=table.col("speed") * KMH, s=14, cmap="viridis")
    ax.axvline(NU_YC_TABLE1 * 1e3, color="tab:red", ls="-.", lw=1.2, label="ν_yc (Table 1)")
    peak = creep_peak(table)
    if peak is not None:
        ax.axvline(peak[0] * 1e3, color="tab:red", ls="--", lw=1.0,
                   label=f"peak at {peak[0] * 1e3:.1f} ‰ (slowest line)")
    ax.set_xscale("log")
    ax.xaxis.set_major_formatter(ScalarFormatter())
    ax.xaxis.set_minor_formatter(NullFormatter())
    ax.set_xlabel("|lateral creepage| inner leading wheel [‰]")
    ax.set_ylabel("|F_y| / N inner leading wheel [-]")
    ax.set_title("(c) inner wheel on its creep characteristic", fontsize=9)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)
    ax.figure.colorbar(sc, ax=ax, label="speed [km/h]")


def draw_flange_forces(ax, table: SweepTable) -> None:
    """Panel (d): the guiding forces against R on the lines of constant speed."""
    R, v = table.col("radius"), table.col("speed")
    speeds = np.unique(v)
    colours = _speed_colours(speeds.size)
    for name, style, label in (("N_leading_outer_flange", "-", "outer leading flange"),
                               ("N_trailing_inner_flange", ":", "inner trailing flange"),
                               ("N_leading_inner_back", "--", "inner leading flange back")):
        if not table.has(name):
            continue
        force = table.col(name) * 1e-3
        if not np.any(force > 0):
            continue
        for k, speed in enumerate(speeds):
            sel = np.flatnonzero(v == speed)
            sel = sel[np.argsort(R[sel])]
            ax.plot(R[sel], force[sel], style, color=colours[k], lw=1.0)
        ax.plot([], [], style, color="k", label=label)
    ax.set_xscale("log")
    ax.set_xlabel("curve radius R [m]")
    ax.set_ylabel("normal force [kN]; one line per speed")
    ax.set_title("(d) guiding forces (colours as in (a))", fontsize=9)
    ax.grid(True, which="both", alpha=0.3)
    if ax.get_legend_handles_labels()[1]:
        ax.legend(fontsize=7)


def figure_curving(table: SweepTable) -> Figure:
    fig = Figure(figsize=(15, 11), layout="constrained")
    axes = fig.subplots(2, 2).ravel()
    draw_aoa_against_radius(axes[0], table)
    draw_regime_plane(axes[1], table)
    draw_creep_operating_points(axes[2], table)
    draw_flange_forces(axes[3], table)
    fig.suptitle(f"Steady-state curving of the two-axle bogie ({len(table)} points, "
                 f"{table.manifest['sweep']['name']})")
    return fig


# ---- self-excitation maps ------------------------------------------------------------------
def _axis_names(table: SweepTable) -> tuple[str, str | None]:
    names = [a["name"] for a in table.axes]
    if (table.has("radius") and table.has("speed") and "radius" in names
            and np.unique(table.col("speed")).size > 1):   # a plane, not one speed line
        return "radius", "speed"
    return names[0], (names[1] if len(names) > 1 else None)


def _scale_axis(ax, table: SweepTable, name: str, which: str, factor: float) -> None:
    label = {"radius": "curve radius R [m]", "speed": "speed [km/h]", "mu0": "μ0 [-]",
             "A": "A = μ∞/μ0 [-]"}.get(name, name)
    getattr(ax, f"set_{which}label")(label)
    if table.scale(name) == "log":
        getattr(ax, f"set_{which}scale")("log")


def _factor(name: str) -> float:
    return KMH if name == "speed" else 1.0


def _zero_contour(ax, xs, ys, Z, **style) -> None:
    finite = Z[np.isfinite(Z)]
    if xs.size >= 2 and ys.size >= 2 and finite.size and finite.min() < 0 < finite.max():
        ax.contour(xs, ys, Z, levels=[0.0], **style)


def draw_growth_plane(ax, table: SweepTable, x: str, y: str, minimal: bool) -> None:
    xs, ys, Z = table.grid(x, y, "growth_rate_per_s")
    fx, fy = _factor(x), _factor(y)
    finite = Z[np.isfinite(Z)]
    # each side of zero on its own scale: a weak instability shows red beside strong decay
    lo = min(float(finite.min()), -1e-3) if finite.size else -1.0
    hi = max(float(finite.max()), 1e-3) if finite.size else 1.0
    norm = TwoSlopeNorm(0.0, lo, hi)
    mesh = ax.pcolormesh(xs * fx, ys * fy, np.ma.masked_invalid(Z), shading="nearest",
                         cmap="RdBu_r", norm=norm)
    ax.figure.colorbar(mesh, ax=ax, label="growth rate of the least-damped mode [1/s]")
    _zero_contour(ax, xs * fx, ys * fy, Z, colors="k", linewidths=2.0)
    ax.plot([], [], "k-", lw=2, label="minimal model: zero growth (Hopf curve)"
            if table.kind == "minimal_linear" else "detailed: zero growth")
    if minimal and table.has("minimal_growth_rate_per_s"):
        _, _, Zm = table.grid(x, y, "minimal_growth_rate_per_s")
        _zero_contour(ax, xs * fx, ys * fy, Zm, colors="tab:red", linewidths=1.6,
                      linestyles="--")
        ax.plot([], [], "--", color="tab:red", label="minimal model (own Polach gradient)")
        if table.has("minimal_eff_growth_rate_per_s"):
            _, _, Ze = table.grid(x, y, "minimal_eff_growth_rate_per_s")
            _zero_contour(ax, xs * fx, ys * fy, Ze, colors="tab:orange", linewidths=1.6,
                          linestyles=":")
            ax.plot([], [], ":", color="tab:orange",
                    label="minimal model (detailed contact's gradient)")
        unstable = table.col("minimal_growth_rate_per_s") > 0
        ax.plot(table.col(x)[unstable] * fx, table.col(y)[unstable] * fy, "+",
                color="tab:red", ms=5, label="minimal model unstable")
    if x == "radius" and y == "speed":
        rr = np.geomspace(xs.min(), xs.max(), 100)
        vl = np.sqrt(LATERAL_LIMIT * rr)
        keep = vl <= ys.max() * 1.02       # within the map
        ax.plot(rr[keep], vl[keep] * KMH, "k:", lw=1.5, label=f"{LATERAL_LIMIT} m/s²")
    _scale_axis(ax, table, x, "x", fx)
    _scale_axis(ax, table, y, "y", fy)
    ax.set_title("growth rate Re λ (red: self-excited)", fontsize=9)
    ax.legend(fontsize=7, loc="best")


def draw_frequency_plane(ax, table: SweepTable, x: str, y: str, name: str = "frequency_hz",
                         label: str = "frequency of the least-damped mode [Hz]",
                         log: bool = False) -> None:
    """A map of ``name`` over the two axes, its values written in the cells."""
    from matplotlib.colors import LogNorm
    xs, ys, F = table.grid(x, y, name)
    fx, fy = _factor(x), _factor(y)
    finite = F[np.isfinite(F)]
    spread = log and finite.size and finite.min() > 0 and finite.max() > 10.0 * finite.min()
    norm = LogNorm(finite.min(), finite.max()) if spread else None
    mesh = ax.pcolormesh(xs * fx, ys * fy, np.ma.masked_invalid(F), shading="nearest",
                         cmap="viridis", norm=norm)
    bar = ax.figure.colorbar(mesh, ax=ax, label=label)
    if norm is not None:
        bar.ax.yaxis.set_major_formatter(ScalarFormatter())
        bar.ax.yaxis.set_minor_formatter(NullFormatter())
    if xs.size * ys.size <= 64:
        for i, yv in enumerate(ys):
            for j, xv in enumerate(xs):
                if np.isfinite(F[i, j]):
                    ax.text(xv * fx, yv * fy, f"{F[i, j]:.0f}", ha="center", va="center",
                            fontsize=6, color="w")
    _scale_axis(ax, table, x, "x", fx)
    _scale_axis(ax, table, y, "y", fy)
    ax.set_title(label, fontsize=9)


def draw_growth_lines(ax, table: SweepTable, x: str, y: str, minimal: bool) -> None:
    """Growth rate against the first axis, one line per value of the second."""
    X, Y, G = table.col(x), table.col(y), table.col("growth_rate_per_s")
    values = np.unique(Y)
    colours = _speed_colours(values.size)
    for k, value in enumerate(values):
        sel = np.flatnonzero(Y == value)
        sel = sel[np.argsort(X[sel])]
        label = f"{value * _factor(y):.3g}{' km/h' if y == 'speed' else ''}"
        ax.plot(X[sel] * _factor(x), G[sel], "-o", ms=3, color=colours[k], label=label)
        if minimal and table.has("minimal_growth_rate_per_s"):
            ax.plot(X[sel] * _factor(x), table.col("minimal_growth_rate_per_s")[sel], "--",
                    color=colours[k], lw=0.9)
    ax.axhline(0.0, color="k", lw=0.8)
    finite = G[np.isfinite(G)]
    if finite.size:  # the minimal model's strongly damped points would hide the boundary
        ax.set_ylim(max(finite.min(), -20.0) - 0.5, max(finite.max(), 2.5) + 0.5)
    _scale_axis(ax, table, x, "x", _factor(x))
    ax.set_ylabel("growth rate [1/s] (dashed: minimal model)")
    ax.set_title(f"growth rate; one line per {y}", fontsize=9)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=6, ncol=2)


def figure_growth(table: SweepTable, minimal: bool) -> Figure:
    x, y = _axis_names(table)
    if y is None:
        fig = Figure(figsize=(7, 5), layout="constrained")
        ax = fig.subplots()
        X = table.col(x)
        order = np.argsort(X)
        ax.plot(X[order] * _factor(x), table.col("growth_rate_per_s")[order], "-o",
                label="detailed" if table.kind != "minimal_linear" else "minimal model")
        if minimal and table.has("minimal_growth_rate_per_s"):
            ax.plot(X[order] * _factor(x), table.col("minimal_growth_rate_per_s")[order], "--s",
                    color="tab:red", label="minimal model at the same operating point")
        ax.axhline(0.0, color="k", lw=0.8)
        ax.legend(fontsize=8)
        _scale_axis(ax, table, x, "x", _factor(x))
        ax.set_ylabel("growth rate [1/s]")
        return fig
    fig = Figure(figsize=(15, 11), layout="constrained")
    axes = fig.subplots(2, 2).ravel()
    draw_growth_plane(axes[0], table, x, y, minimal)
    draw_frequency_plane(axes[1], table, x, y)
    if table.has("polygon_order"):
        draw_frequency_plane(axes[2], table, x, y, "polygon_order",
                             "polygon order (24) f·πD/V of the least-damped mode", log=True)
    draw_growth_lines(axes[3], table, x, y, minimal)
    fig.suptitle(f"Self-excitation: least-damped mode of the linearisation at the steady state "
                 f"({len(table)} points, {table.manifest['sweep']['name']})")
    return fig


def _varying(table: SweepTable) -> list[str]:
    """Parameter names that differ between the rows (listed points and axes)."""
    listed = table.manifest["sweep"].get("points") or [{}]
    names = list(listed[0]) + [a["name"] for a in table.axes]
    return [n for n in names if len({repr(r.get(n)) for r in table.rows}) > 1]


def figure_time_checks(table: SweepTable) -> Figure:
    fig = Figure(figsize=(8, 6), layout="constrained")
    ax = fig.subplots()
    lin, sim = table.col("growth_rate_per_s"), table.col("sim_growth_rate_per_s")
    agree = table.col("verdict_agrees")
    excited = table.col("sim_self_excited")
    names = _varying(table)
    finite = np.concatenate([lin[np.isfinite(lin)], sim[np.isfinite(sim)]])
    top = (finite.max() + 1.0) if finite.size else 1.0
    for i in range(len(table)):
        colour = "tab:green" if agree[i] == 1 else "tab:red"
        # no growth phase in the record (it starts at or near its limit cycle): on the edge
        y, marker = (sim[i], "o") if np.isfinite(sim[i]) else (top, "^")
        ax.plot(lin[i], y, marker, color=colour, ms=8)
        label = ", ".join(f"{n}={table.rows[i][n]:.3g}" for n in names) or f"point {i}"
        label += f"; sim {table.rows[i].get('sim_vibration_frequency_hz') or float('nan'):.0f} Hz"
        if not np.isfinite(sim[i]):
            label += ", " + ("self-excited" if excited[i] == 1 else "at rest") + ", no growth fit"
        ax.annotate(label, (lin[i], y), fontsize=7, xytext=(4, 4), textcoords="offset points")
    if finite.size:
        lo, hi = finite.min() - 0.5, finite.max() + 0.5
        ax.plot([lo, hi], [lo, hi], "k:", lw=1)
    ax.axhline(0, color="0.5", lw=0.8)
    ax.axvline(0, color="0.5", lw=0.8)
    ax.set_xlabel("linearised growth rate, least-damped mode 20-200 Hz [1/s]")
    ax.set_ylabel("simulated growth rate of ẏ_Rc [1/s] (▲: no growth phase to fit)")
    ax.set_title("time-simulation checks (green: the verdicts agree, red: they do not)")
    return fig


# ---- the minimal model's Hopf curve over R x V (map 4) -------------------------------------
def figure_rv_hopf(result: dict, radius: np.ndarray, speed: np.ndarray,
                   stability: np.ndarray | None = None) -> Figure:
    """The continued Hopf (and fold-of-cycles) curves of ``trambogie minimal bifurcation2
    --curving`` over track-centre radius and speed, on the stored map's points.

    Parameters
    ----------
    result : the command's summary (points with radius [m], speed [m/s], inside_table).
    radius, speed : the curving table's points [m], [m/s].
    stability : the map's point-wise minimal-model class ("stable", ...) if stored.
    """
    fig = Figure(figsize=(8.0, 6.0))
    ax = fig.add_subplot()
    if stability is not None:
        unstable = np.array([s != "stable" for s in stability])
        ax.plot(radius[~unstable], speed[~unstable] * KMH, ".", color="0.6", ms=4,
                label="map point, minimal model stable")
        ax.plot(radius[unstable], speed[unstable] * KMH, "+", color="tab:red", ms=6,
                label="map point, minimal model unstable (point-wise, map 3)")
    else:
        ax.plot(radius, speed * KMH, ".", color="0.6", ms=4, label="map point")
    for k, c in enumerate(result["hopf_curves"]):
        _draw_curve(ax, c["points"], "k", 2.0, "Hopf curve (continued)" if k == 0 else None)
    for k, c in enumerate(result["lpc_curves"]):
        _draw_curve(ax, c["points"], "tab:blue", 1.6, "fold of cycles" if k == 0 else None)
    for b in result["bautin"]:
        r, v = _track_centre_of(b, result)
        ax.plot(r, v * KMH, "*", color="tab:purple", ms=14,
                label=f"Bautin point ({r:.1f} m, {v * KMH:.1f} km/h)")
    rr = np.geomspace(radius.min(), radius.max(), 100)
    ax.plot(rr, np.sqrt(LATERAL_LIMIT * rr) * KMH, "k:", lw=1.5, label=f"{LATERAL_LIMIT} m/s²")
    ax.plot([], [], "k--", lw=1.2, label="dashed: γ, F_N extrapolated beyond the map")
    ax.set_xscale("log")
    ax.set_xlabel("curve radius R [m] (track centre)")
    ax.set_ylabel("speed [km/h]")
    ax.set_ylim(0, min(1.3 * float(speed.max() * KMH), float(
        max(p["speed"] for c in result["hopf_curves"] for p in c["points"]) * KMH * 1.3)
        if result["hopf_curves"] else float(speed.max() * KMH)))
    ax.grid(True, which="both", alpha=0.3)
    f = [p["frequency_hz"] for c in result["hopf_curves"] for p in c["points"]]
    title = "minimal model, Hopf curve in R × V with γ(R, V), F_N(R, V) of the detailed map"
    if f:
        title += f"\n(frequency on the curve {np.mean(f):.2f} Hz; unstable inside the curve)"
    ax.set_title(title, fontsize=9)
    ax.legend(fontsize=7, loc="upper left", framealpha=0.9)
    return fig


def _track_centre_of(item: dict, result: dict) -> tuple[float, float]:
    """(R, v) of a codim-2 point given in (rC, v_outer): R = rC − l/2, v = v_outer R / rC."""
    half = result.get("track_width", 1.5) / 2.0
    r = item["rC"] - half
    return r, item["v_outer"] * r / item["rC"]


def _draw_curve(ax, pts: list[dict], colour: str, lw: float, label: str | None) -> None:
    r = np.array([p["radius"] for p in pts])
    v = np.array([p["speed"] for p in pts]) * KMH
    inside = np.array([p["inside_table"] for p in pts])
    # solid where the table is interpolated, dashed where extrapolated: one line per run of
    # points on the same side, sharing their end points so that the curve is continuous
    start = 0
    for k in range(1, len(pts) + 1):
        if k == len(pts) or inside[k] != inside[start]:
            end = min(k + 1, len(pts))
            ax.plot(r[start:end], v[start:end], "-" if inside[start] else "--", color=colour,
                    lw=lw, label=label if start == 0 else None)
            start = k


def write_rv_hopf_figure(result: dict, radius, speed, stability, path: str | Path) -> Path:
    """Draw :func:`figure_rv_hopf` into ``path``."""
    fig = figure_rv_hopf(result, np.asarray(radius), np.asarray(speed),
                         None if stability is None else np.asarray(stability, dtype=object))
    FigureCanvasAgg(fig)
    fig.savefig(path, dpi=DPI)
    return Path(path)
