"""Running mechanisms: the actions a state or section runs (line trace, drive,
straight, turns, step climb, line return, barcode run, route planning and driving)."""
