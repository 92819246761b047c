"""Control mechanisms: the computations running mechanisms use (PID, Advanced PID,
normalisation, battery compensation, steering geometry, odometry, steady circles)."""
