"""Input: window events -> world edits through the key-binding table (no physics, no GL)."""
