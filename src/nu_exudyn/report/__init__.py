"""The edge of the package: figures (matplotlib) and the HTML report (jinja2). The core never imports this."""
