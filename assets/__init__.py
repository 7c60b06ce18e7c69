"""The toolbar icons of the tools that are not obstacle kinds (tool-*.svg); the kinds carry their own."""
