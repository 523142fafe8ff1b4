# expect: 4:46 human_leads and robot_leads must differ
controller:
  type: switching
  switching: {human_leads: lqr, robot_leads: lqr}
