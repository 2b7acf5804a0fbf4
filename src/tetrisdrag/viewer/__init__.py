"""The browser viewer of one run: a live Bokeh server and a self-contained HTML export."""
