# The paper's arm and IAC (eqs. 15-23, gains of Section 5) on the paper's path p1 -> p2, in
# free space: no wall, so S = 0 and both axes are impedance-controlled (eq. 7 with f_e = 0),
# and no force is commanded (task.force absent). metrics.json has no force metrics.
extends: ../paper/_iac.yaml
name: free_paper_iac
environment:
  wall: null
  stiffness: null
  damping: null
task:
  force: null
simulation:
  dt: 0.001
