image: floor.png
resolution: 0.0500
origin: [0.0000, 0.0000, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
