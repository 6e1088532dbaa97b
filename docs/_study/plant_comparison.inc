- On Pinocchio's plant the tuned ranking by J is hybrid, parallel, baseline, iac, dac, admittance, seraji_colbert, impedance.
- On mujoco matched, the ranking holds: no pair of the 28 swaps. The order here is hybrid, parallel, baseline, iac, dac, admittance, seraji_colbert, impedance.
- Its largest stable T_s equals Pinocchio's for 8 of 8 controllers.
- On mujoco native, 10 of the 28 pairs swap (the first of each pair is ahead on Pinocchio, behind here: baseline/admittance, hybrid/admittance, admittance/impedance, admittance/seraji_colbert, hybrid/baseline, baseline/impedance, baseline/seraji_colbert, hybrid/impedance, hybrid/seraji_colbert, seraji_colbert/impedance); dac, iac, parallel fail a scenario here (not ok), outside the ranking. The order here is impedance, seraji_colbert, admittance, baseline, hybrid.
- Its largest stable T_s equals Pinocchio's for 5 of 8 controllers.

| controller | J pinocchio | J mujoco matched | J mujoco native | T_s max pinocchio [ms] | T_s max mujoco matched [ms] | T_s max mujoco native [ms] | approach peak pinocchio [N] | approach peak mujoco matched [N] | approach peak mujoco native [N] |
|---|---|---|---|---|---|---|---|---|---|
| dac | 0.294 | 0.294 | not ok | 2 | 2 | < 1 | 49.9 | 49.9 | not ok |
| iac | 0.215 | 0.215 | not ok | 2 | 2 | < 1 | 50.0 | 50.0 | not ok |
| baseline | 0.128 | 0.128 | 2786.185 | 2 | 2 | 2 | 50.0 | 50.0 | 984.9 |
| impedance | 14.846 | 14.846 | 45.967 | 6 | 6 | 6 | 21.7 | 21.7 | 25.2 |
| admittance | 0.396 | 0.396 | 465.225 | 2 | 2 | 2 | 49.9 | 49.9 | 185.9 |
| parallel | 0.095 | 0.095 | not ok | 2 | 2 | < 1 | 50.0 | 50.0 | not ok |
| hybrid | 0.078 | 0.078 | 2934.560 | 2 | 2 | 2 | 58.6 | 58.6 | 939.4 |
| seraji_colbert | 0.584 | 0.584 | 46.174 | 2 | 2 | 2 | 50.0 | 50.0 | 157.1 |
