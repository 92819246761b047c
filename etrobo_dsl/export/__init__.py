"""Artefacts generated from the catalog and the IR: the JSON Schema of the YAML syntax
(:mod:`.schema`) and state-machine diagrams (:mod:`.graph`)."""
