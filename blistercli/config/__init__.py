"""What the user writes, read once: the schema engine, the shared sections, each
command's schema, and the resolved, frozen specs everything below takes."""
