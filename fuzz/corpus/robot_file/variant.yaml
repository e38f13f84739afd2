# a longer-legged variant; every key not given keeps the paper's value
d: 0.34
e: 0.38
body_height: 0.66
gamma_deg: [80.0, 180.0]
