- On Pinocchio's plant the tuned ranking by J is baseline, admittance, dac, iac, seraji_colbert, parallel, hybrid, impedance.
- On mujoco matched, the ranking holds: no pair of the 28 swaps. The order here is baseline, admittance, dac, iac, seraji_colbert, parallel, hybrid, impedance.
- Its largest stable T_s equals Pinocchio's for 8 of 8 controllers.
- On mujoco native, 25 of the 28 pairs swap (the first of each pair is ahead on Pinocchio, behind here: baseline/admittance, admittance/hybrid, admittance/iac, admittance/impedance, admittance/parallel, admittance/seraji_colbert, baseline/dac, baseline/hybrid, baseline/iac, baseline/impedance, baseline/parallel, baseline/seraji_colbert, dac/hybrid, dac/iac, dac/impedance, dac/parallel, dac/seraji_colbert, iac/hybrid, parallel/hybrid, seraji_colbert/hybrid, iac/impedance, iac/parallel, iac/seraji_colbert, parallel/impedance, seraji_colbert/impedance). The order here is hybrid, impedance, seraji_colbert, parallel, iac, admittance, dac, baseline.
- Its largest stable T_s equals Pinocchio's for 5 of 8 controllers.

| controller | J pinocchio | J mujoco matched | J mujoco native | T_s max pinocchio [ms] | T_s max mujoco matched [ms] | T_s max mujoco native [ms] | approach peak pinocchio [N] | approach peak mujoco matched [N] | approach peak mujoco native [N] |
|---|---|---|---|---|---|---|---|---|---|
| dac | 1.059 | 1.060 | 930.439 | 3 | 3 | 2 | 49.8 | 49.8 | 537.9 |
| iac | 1.461 | 1.461 | 278.362 | 3 | 3 | 3 | 49.8 | 49.8 | 190.5 |
| baseline | 0.227 | 0.227 | 1752.450 | 6 | 6 | 5 | 50.0 | 50.0 | 1087.4 |
| impedance | 16.682 | 16.682 | 47.315 | 10 | 10 | 10 | 36.0 | 36.0 | 38.9 |
| admittance | 0.883 | 0.883 | 443.766 | 3 | 3 | 2 | 49.8 | 49.8 | 453.0 |
| parallel | 2.934 | 2.935 | 103.319 | 6 | 6 | 6 | 49.5 | 49.5 | 238.3 |
| hybrid | 3.350 | 3.350 | 46.100 | 8 | 8 | 8 | 51.8 | 51.8 | 153.2 |
| seraji_colbert | 1.766 | 1.766 | 47.355 | 10 | 10 | 10 | 49.8 | 49.8 | 97.1 |
