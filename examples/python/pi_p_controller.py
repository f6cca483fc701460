"""The benchmark's PI-P controller written in Python: what a controller of your own looks like.

A study names it by file and class (docs/python.md):

    [controllers.PI-P-python]
    type = "python"
    script = "pi_p_controller.py"
    class = "PiP"

and rths.simulate / rths.evaluate take an object directly: rths.simulate(controller=PiP(kp=3)).

The law is that of the built-in "pi-p" (docs/model.md, section 5), step by step in the same order
of floating-point operations, so its runs give the built-in's bits:

    y_p  = DA( G_T( AD(x_d) ) ),      G_T(s) = (b1 s + b0)/(s + a0)
    y_gc = DA( PI( AD(y_p - x_m) ) ), PI(s) = Kp + Ki/s

both filters discretised by Tustin's rule at the loop's step, and the A/D and D/A converters
saturating at +-3.8 m and quantising to 2^-18 m. The state the engine keeps: the two filters'
states. The object holds only constants.
"""

import math

DT_S = 1.0 / 4096  # the benchmark's loop step, s
CONVERTER_RANGE_M = 3.8
CONVERTER_RESOLUTION_M = 2.0 ** -18


def tustin(b1, b0, a1, a0, dt_s):
    """(n0, n1, d1) of (b1 s + b0)/(a1 s + a0) discretised by Tustin's rule at dt_s."""
    c = 2.0 / dt_s
    den = a1 * c + a0
    return (b1 * c + b0) / den, (b0 - b1 * c) / den, (a0 - a1 * c) / den


def round_half_away(x):
    t = float(math.trunc(x))
    return t + math.copysign(1.0, x) if abs(x - t) >= 0.5 else t


def quantize(u):
    return round_half_away(u / CONVERTER_RESOLUTION_M) * CONVERTER_RESOLUTION_M


def clamp(u):
    return -CONVERTER_RANGE_M if u < -CONVERTER_RANGE_M else (CONVERTER_RANGE_M if CONVERTER_RANGE_M < u else u)


def analog_to_digital(u):
    return quantize(clamp(u))


def digital_to_analog(u):
    return clamp(quantize(u))


class PiP:
    """PI-P with the benchmark's gains by default (kp = 2, ki = 95 1/s, the phase lead of G_T)."""

    states = 2  # the lead filter's state, the PI's state

    def __init__(self, kp=2.0, ki_per_s=95.0, lead_b1_s=50.83163360273612, lead_b0=8570.397339444286,
                 lead_a0_per_s=8570.397339444286):
        self.lead = tustin(lead_b1_s, lead_b0, 1.0, lead_a0_per_s, DT_S)
        self.pi = tustin(kp, ki_per_s, 1.0, 0.0, DT_S)

    def update(self, t_s, x_d_m, v_d_mps, a_d_mps2, x_m_m, f_m_N, state):
        n0, n1, d1 = self.lead
        u = analog_to_digital(x_d_m)
        y = n0 * u + state[0]
        state[0] = n1 * u - d1 * y
        y_p = digital_to_analog(y)
        n0, n1, d1 = self.pi
        e = analog_to_digital(y_p - x_m_m)
        y = n0 * e + state[1]
        state[1] = n1 * e - d1 * y
        return digital_to_analog(y)
