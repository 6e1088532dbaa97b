# DAC, tuned by the tuned comparison's protocol B (seed 0, the best of seeds 0-2; J = 9.92143;
# docs/studies.md). From its best.yaml: Best trial 7 of a tune of paper/dac_1ms: objective 9.92143; controller.alpha0 = 8.63577e-05, loops.position.omega = 412.27, loops.position.zeta = 2.00029, loops.force.omega = 4.10221.
extends: ../../paper/dac_1ms.yaml
name: tuned_robust_dac
controller:
  kind: dac
  K1: [1649.3225729368853, 1649.3225729368853]
  Lambda: 103.05245792516601
  alpha0: 8.635765076946647e-05
  alpha1: 0.0
  beta: 1.0
  adaptation_rule: forward
impedance:
  M_d: [594.2429660460632, 594.2429660460632]
  K_d: [250.0, 250.0]
  B_d: critical
