"""A stand-in for the official ET Robocon simulator (``etrobo-dsl sim-server``): the
official UDP protocol (:mod:`.protocol`) in front of our simulator (:mod:`.server`)."""
