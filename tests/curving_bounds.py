"""Rigid-bogie curving kinematics: the band in which the angles of attack must lie.

A two-axle bogie frame is rigid in plan; each axle sits square in it up to its primary
suspension and runs between its two flange contacts.  With the leading axle against the
outer rail (its lateral offset from the local track centre line -σ, the outer side taken
as -y) and the trailing axle anywhere between the outer and the inner flange (-σ … +σ),
the frame's yaw relative to the straight is ψ_f = (Y_lead - Y_trail)/(2a), Y the lateral
positions in the straight's frame, a the half wheelbase.  The leading axle's angle of
attack is ψ_f minus the track heading at the leading axle, the trailing axle's ψ_f minus
the heading at the trailing axle.  On the circular curve (both axles in it) this gives
the classical band -a/R - σ/a <= aoa_lead <= -a/R (radial steering would be 0).

σ is the flangeway clearance of the model's wheel/rail pair (the shift of the rigid
wheelset at which its flange touches, from the contact geometry itself).  ``allowance``
widens the band for what the rigid picture leaves out: the lateral flexibility between
the rail-guided rims and the axle (primary springs, resilient layers, axlebridge), for
which the tests use the flange force over the two primary lateral springs
(:func:`flexibility_allowance`).
"""

from __future__ import annotations

import numpy as np

from trambogie.bogie.contact_force import default_profiles
from trambogie.contact.wheel import Wheelset


def flangeway_clearance(params, gauge: float) -> float:
    """Lateral shift [m] at which the centred rigid wheelset's flange touches (zero yaw)."""
    wheel, rail = default_profiles()
    ws = Wheelset(wheel, rail, params.wheel_radius, gauge,
                  wheel_offset=0.5 * params.wheel_spacing)
    return ws.flange_contact_onset()


def centreline_offset(s_in_curve: float, radius: float) -> tuple[float, float]:
    """Lateral offset [m] of the track centre line from the straight's line, and its heading
    [rad], at arc length ``s_in_curve`` past the entry of a curve without transition (left
    positive; second order in s/R)."""
    if s_in_curve <= 0.0:
        return 0.0, 0.0
    return s_in_curve**2 / (2.0 * radius), s_in_curve / radius


def aoa_bands(half_wheelbase: float, radius: float, s_lead: float, s_trail: float,
              sigma: float, allowance: float, sign: float = 1.0):
    """Bands (lo, hi) [rad] of the leading and trailing angles of attack.

    Parameters
    ----------
    half_wheelbase : a [m].
    radius : curve radius R [m].
    s_lead, s_trail : arc length of the leading and trailing axle past the curve entry [m]
        (negative: still on the straight).
    sigma : flangeway clearance [m] (:func:`flangeway_clearance`).
    allowance : lateral flexibility allowance per axle [m] (module docstring).
    sign : +1 for a left curve, -1 for a right one (angles mirror).
    """
    y_lead, h_lead = centreline_offset(s_lead, radius)
    y_trail, h_trail = centreline_offset(s_trail, radius)
    a2 = 2.0 * half_wheelbase
    # leading axle at the outer flange (-σ), the trailing one between -σ and +σ; each
    # may be off its rigid position by ±allowance
    psi_lo = (y_lead - y_trail - 2.0 * sigma - 2.0 * allowance) / a2
    psi_hi = (y_lead - y_trail + 2.0 * allowance) / a2
    lead = (psi_lo - h_lead, psi_hi - h_lead)
    trail = (psi_lo - h_trail, psi_hi - h_trail)
    if sign < 0:
        lead, trail = (-lead[1], -lead[0]), (-trail[1], -trail[0])
    return lead, trail


def flexibility_allowance(params, flange_lateral_force: float) -> float:
    """The axle's lateral give [m] under the flange force [N]: the force over the two
    primary lateral springs of the axle (the resilient layers and the axlebridge add
    deflections of the same order between the rims and the axle centre)."""
    return abs(flange_lateral_force) / (2.0 * params.primary_stiffness[1])


def steady_window(scenario, data) -> np.ndarray:
    """Samples of a saved run in its last ``steady_window`` (the summary's steady state)."""
    s = scenario.settings
    return data["t"] >= s.t_end - s.steady_window - 1e-9


def run_aoa_bands(scenario, data):
    """The bands of :func:`aoa_bands` for a saved run's steady window: its bogie position,
    the model's clearance and the allowance from the outer leading flange's largest
    lateral force there."""
    from trambogie.vehicle.flat import to_flat
    p, track = to_flat(scenario.model), scenario.track()  # the two-axle bogie's flat names
    sel = steady_window(scenario, data)
    outer = track.outer_side
    flange = (data[f"contact.bogie1.axle1.{outer}.normal_force"][sel, 1]
              * data[f"contact.bogie1.axle1.{outer}.normal"][sel, 1, 1])
    a = 0.5 * p.wheelbase
    s_centre = float(np.mean(data["track_s"][sel])) - track.curve_entry
    sign = 1.0 if track.direction == "left" else -1.0
    return aoa_bands(a, track.radius, s_centre + a, s_centre - a,
                     flangeway_clearance(p, track.gauge),
                     flexibility_allowance(p, float(np.max(np.abs(flange)))), sign)
