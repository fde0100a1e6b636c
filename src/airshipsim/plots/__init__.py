"""Plot style shared by every figure: a colour per controller, IEEE column sizes, headless Agg."""
