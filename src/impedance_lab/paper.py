"""Reference numbers of the paper (Baptista & Sa da Costa, Table 1 and Section 5 text).

Table 1's columns are read as T_s = 1 ms (DAC, IAC) and T_s = 2 ms (DAC, IAC): the FLOPS row
(1.55, 2.93, 0.77, 1.46 ×10⁶) only fits that reading (docs/experiment.md, "The metrics").
"""

from __future__ import annotations

__all__ = ["CLAIMS", "PAPER_RUNS", "TABLE1"]

#: (controller, T_s [s]) -> SSE(y) [m²], SSE(ẏ) [m²/s²], SSE(f_e) [N²], MATLAB FLOPS.
TABLE1: dict[tuple[str, float], dict[str, float]] = {
    ("dac", 0.001): {
        "sse_position": 5.45e-6,
        "sse_velocity": 0.0028,
        "sse_force": 56.11,
        "flops": 1.55e6,
    },
    ("iac", 0.001): {
        "sse_position": 6.68e-6,
        "sse_velocity": 0.0034,
        "sse_force": 45.61,
        "flops": 2.93e6,
    },
    ("dac", 0.002): {
        "sse_position": 3.48e-6,
        "sse_velocity": 0.0024,
        "sse_force": 27.65,
        "flops": 0.77e6,
    },
    ("iac", 0.002): {
        "sse_position": 4.04e-6,
        "sse_velocity": 0.0018,
        "sse_force": 22.71,
        "flops": 1.46e6,
    },
}

#: Text claims of Section 5: position and force errors below these (IAC), at 1 and 2 ms.
CLAIMS = {"max_abs_position_error_mm": 0.3, "max_abs_force_error": 0.6}

#: The six paper runs of configs/paper/, in table order.
PAPER_RUNS = ("dac_1ms", "iac_1ms", "dac_2ms", "iac_2ms", "dac_4ms", "iac_4ms")
