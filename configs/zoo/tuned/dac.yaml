# DAC, tuned by the tuned comparison's protocol A (seed 1, the best of seeds 0-2; J = 4.00998;
# docs/studies.md). From its best.yaml: Best trial 2 of a tune of paper/dac_1ms: objective 4.00998; controller.alpha0 = 0.00345493, loops.position.omega = 910.253, loops.position.zeta = 0.108579, loops.force.omega = 23.7064.
extends: ../../paper/dac_1ms.yaml
name: tuned_dac
controller:
  kind: dac
  K1: [197.66916178125723, 197.66916178125723]
  Lambda: 4191.652320620163
  alpha0: 0.003454927152172668
  alpha1: 0.0
  beta: 1.0
  adaptation_rule: forward
impedance:
  M_d: [17.793764087518745, 17.793764087518745]
  K_d: [250.0, 250.0]
  B_d: critical
