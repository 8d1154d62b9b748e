# A navigation suite of the kind a UUV trial carries; numbers are typical of the class, chosen
# here (not a particular product): an inertial navigation system for attitude and rates, a
# Doppler velocity log for the body velocities, a depth sensor, and an acoustic positioning fix.
name: ins_dvl_depth
description: INS 20 Hz, DVL 5 Hz, depth 10 Hz, acoustic position fix 1 Hz (typical noise)
units: si          # sigma and bias of lengths and speeds in m and m/s (converted for fss vehicles)
channels:
  phi:   {rate: 20, sigma: 0.05}      # deg
  theta: {rate: 20, sigma: 0.05}      # deg
  psi:   {rate: 20, sigma: 0.1}       # deg
  p:     {rate: 20, sigma: 0.05}      # deg/s
  q:     {rate: 20, sigma: 0.05}      # deg/s
  r:     {rate: 20, sigma: 0.05}      # deg/s
  u:     {rate: 5, sigma: 0.01, dropout: 0.02}   # m/s (DVL)
  v:     {rate: 5, sigma: 0.01, dropout: 0.02}
  w:     {rate: 5, sigma: 0.01, dropout: 0.02}
  z:     {rate: 10, sigma: 0.02}      # m (pressure depth)
  x:     {rate: 1, sigma: 1.0, dropout: 0.05}    # m (acoustic fix)
  y:     {rate: 1, sigma: 1.0, dropout: 0.05}
  rpm:   {rate: 10, sigma: 1.0}       # rpm
