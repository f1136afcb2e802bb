"""meltran_viz: adaptive biped walking over sensed ground (Kajita & Tani)."""
