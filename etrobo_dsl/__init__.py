"""etrobo_dsl: strategy language, linter, simulator and runtime for line-tracing robots."""

__version__ = "0.1.0"
