"""Detection mechanisms: what a running strategy needs to know (stall, T-junction,
line lost/found, distances, sonar, grey marker, barcode decoding)."""
