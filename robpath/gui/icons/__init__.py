"""The toolbar icons of the editor tools that are not obstacle kinds (``tool-*.svg``); each obstacle kind carries
its own (``robpath.model.obstacles``)."""
