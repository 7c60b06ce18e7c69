"""The scenario editor: the canvas, its tools, the items it draws, the property panel and the undoable edits."""
