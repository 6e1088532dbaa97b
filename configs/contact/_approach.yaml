# The paper's task, but the arm starts 20 mm in front of the wall, at rest: a free-space
# approach under the paper's cycloidal force command, an impact, then the paper's task.
robot: {}
initial_state:
  q: null
  ik: {position: [0.412, -0.432], elbow: 1}   # tool at (0.412, -0.432) m, the paper's branch
  on_wall: false                              # allowed to start off the wall
task:
  position:
    start: [0.412, -0.432]                    # x is force-controlled: only y follows x_d
    goal: [0.412, 0.432]
