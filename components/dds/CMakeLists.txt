# DDS layer: filled in by the foundation work
