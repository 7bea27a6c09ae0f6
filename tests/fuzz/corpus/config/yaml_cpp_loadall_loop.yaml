# RH-NBV# RH-NBV on t on the smhbuiltin:qukrciuall built-in test scene:n:
  ,max_time_s: 1800
