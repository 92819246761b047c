"""Command-line interface (composition root). Commands live one module each."""
