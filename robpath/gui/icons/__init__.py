"""The toolbar's SVG icons (package data loaded by ``robpath.gui.toolbar``)."""
