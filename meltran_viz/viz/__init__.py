"""Browser layer (viser): draws a Walker and its log; computes no physics."""
