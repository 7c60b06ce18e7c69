"""Static figures (PNG, SVG, PDF) drawn with matplotlib's Agg canvas; importing this package selects no backend
and changes no global matplotlib state."""

from robpath.plots.field_plot import PLOT_KINDS, PLOT_SUFFIXES, cmd_field, plot_field

__all__ = ["PLOT_KINDS", "PLOT_SUFFIXES", "cmd_field", "plot_field"]
