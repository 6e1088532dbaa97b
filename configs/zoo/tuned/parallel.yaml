# parallel, tuned by 'impedance-lab tune tuned_comparison/parallel'
# (seed 0; see the docs' tuning page). From its best.yaml: Best trial 144 of a tune of zoo/parallel: objective 0.956245; controller.Kp = 8788.28, controller.Kd = 550.836, controller.KI = 0.0130477.
extends: ../../zoo/parallel.yaml
name: tuned_parallel
controller: {kind: parallel, Kp: 8788.28437559782, Kd: 550.8357256715543, KF: 0.0,
  KI: 0.013047711337731045}
