# Contact loss and regain: at t = 1.4 s the wall retreats 30 mm in 10 ms (faster than the tool
# can follow), stays back 0.3 s, and returns in 50 ms, pushing the tool out again.
environment:
  wall:
    retreat:
      times: [0.0, 1.4, 1.41, 1.71, 1.76]
      values: [0.0, 0.0, 0.030, 0.030, 0.0]    # [m], away from the robot
