# One radar detection. SI units. Same fields as RadarDetection.idl.
float32 x                       # m, vehicle frame (base_link)
float32 y                       # m, vehicle frame
float32 range                   # m, sensor frame
float32 azimuth                 # rad, sensor frame, counter-clockwise positive
float32 range_rate              # m/s, raw radial speed, negative = approaching
float32 range_rate_compensated  # m/s, ego-motion compensated
float32 rcs                     # dBsm
