"""One thin module per pipeline stage: each composes objects from the config and calls the library."""
