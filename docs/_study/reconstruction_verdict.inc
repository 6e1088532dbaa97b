Ours: IAC/DAC SSE(f_e) 1.000 and 1.000 at 1 ms and 2 ms.

**8 of the table's candidates pass at both rates:**

- `controller.integral_rule×controller.lambda2` = trapezoid & 5: 0.809 and 0.809 at 1 ms and 2 ms (Table 1: 0.813 and 0.821).
- `controller.integral_rule×controller.lambda2` = backward & 4: 0.859 and 0.859 at 1 ms and 2 ms (Table 1: 0.813 and 0.821).
- `controller.integral_rule×controller.lambda2` = backward & 4.5: 0.834 and 0.834 at 1 ms and 2 ms (Table 1: 0.813 and 0.821).
- `controller.integral_rule×controller.lambda2` = backward & 5: 0.809 and 0.809 at 1 ms and 2 ms (Table 1: 0.813 and 0.821).
- `controller.integral_rule×controller.lambda2` = backward & 5.5: 0.783 and 0.783 at 1 ms and 2 ms (Table 1: 0.813 and 0.821).
- `controller.integral_rule×controller.lambda2` = trapezoid & 4: 0.858 and 0.858 at 1 ms and 2 ms (Table 1: 0.813 and 0.821).
- `controller.integral_rule×controller.lambda2` = trapezoid & 4.5: 0.834 and 0.834 at 1 ms and 2 ms (Table 1: 0.813 and 0.821).
- `controller.integral_rule×controller.lambda2` = trapezoid & 5.5: 0.783 and 0.790 at 1 ms and 2 ms (Table 1: 0.813 and 0.821).

Every passing combination has λ₂ = 4–5.5 m/(N·s²) (of the values swept), 27–37× the printed 0.15 read in SI: if the paper's simulation summed ∫Δf with sample k included, its λ₂ was not 0.15 m/(N·s²).

**The readings of λ₂'s unit** (the printed 0.15 converted to SI; ratios at 1 ms and 2 ms):

- SI, m/(N·s²) (λ₂ = 0.15): 1.000 and 1.000; fails.
- SI, m/(N·s²) with the backward rule (λ₂ = 0.15): 1.000 and 1.000; fails.
- lengths in mm (lambda2 = 0.00015): 1.003 and 1.003; fails.
- forces in kgf (lambda2 = 0.0152957): 1.003 and 1.003; fails.
- ∫Δf as a sum of samples (integral_scale = 1000 / 500): IAC diverged (t = 0.167 s); IAC diverged (t = 0.204 s); fails.

No reading of the printed unit passes, with any rule: none supplies the factor.

**What changed:** the earlier conclusion, *no single choice passes at both rates*, still holds for single choices, but no longer for the study: a discretization rule crossed with λ₂ passes.

At 1 ms only (ratio and SSE(y) there): `controller.lambda2` = 5 (0.809); `environment.sensor.noise_std` = 0.08 (0.808); `controller.adaptation_rule×controller.lambda2` = trapezoid & 5 (0.809); `noise_density` = σ = 0.08 / 0.05657 N (0.808).

At 2 ms only (ratio and SSE(y) there): `environment.sensor.noise_std` = 0.02828 (0.868); `noise_density` = σ = 0.04 / 0.02828 N (0.868).
