- On Pinocchio's plant the tuned ranking by J is baseline, admittance, iac, dac, seraji_colbert, hybrid, parallel, impedance.
- On mujoco matched, the ranking holds: no pair of the 28 swaps. The order here is baseline, admittance, iac, dac, seraji_colbert, hybrid, parallel, impedance.
- Its largest stable T_s equals Pinocchio's for 8 of 8 controllers.
- On mujoco native, 11 of the 28 pairs swap (the first of each pair is ahead on Pinocchio, behind here: baseline/admittance, admittance/hybrid, admittance/impedance, admittance/seraji_colbert, baseline/hybrid, baseline/impedance, baseline/parallel, baseline/seraji_colbert, seraji_colbert/hybrid, parallel/impedance, seraji_colbert/impedance); dac, iac fail a scenario here (not ok), outside the ranking. The order here is hybrid, impedance, seraji_colbert, admittance, parallel, baseline.
- Its largest stable T_s equals Pinocchio's for 6 of 8 controllers.

| controller | J pinocchio | J mujoco matched | J mujoco native | T_s max pinocchio [ms] | T_s max mujoco matched [ms] | T_s max mujoco native [ms] | approach peak pinocchio [N] | approach peak mujoco matched [N] | approach peak mujoco native [N] |
|---|---|---|---|---|---|---|---|---|---|
| dac | 0.513 | 0.513 | not ok | 2 | 2 | 1 | 49.9 | 49.9 | 380.8 |
| iac | 0.261 | 0.261 | not ok | 2 | 2 | < 1 | 50.0 | 50.0 | not ok |
| baseline | 0.155 | 0.155 | 1666.440 | 3 | 3 | 3 | 50.0 | 50.0 | 978.4 |
| impedance | 14.827 | 14.827 | 46.332 | 5 | 5 | 5 | 17.8 | 17.8 | 21.1 |
| admittance | 0.204 | 0.204 | 273.431 | 2 | 2 | 2 | 71.3 | 71.3 | 204.7 |
| parallel | 0.956 | 0.956 | 443.240 | 3 | 3 | 3 | 49.9 | 49.9 | 309.9 |
| hybrid | 0.727 | 0.727 | 46.100 | 5 | 5 | 5 | 90.6 | 90.6 | 173.6 |
| seraji_colbert | 0.562 | 0.562 | 46.341 | 2 | 2 | 2 | 68.2 | 68.2 | 167.4 |
