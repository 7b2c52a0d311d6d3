"""The PDF is WeasyPrint's rendering of the very same HTML (print rules live in the template's CSS).

WeasyPrint needs Pango (and HarfBuzz-subset, soon): ``.ci/run`` installs them on a Debian machine.
"""
import logging
import warnings


def html_to_pdf(html: str, base_url: str = ".") -> bytes:
    with warnings.catch_warnings():
        # its own notice that a future release will require libharfbuzz-subset: about the machine, not us
        warnings.filterwarnings("ignore", message="HarfBuzz-Subset", category=DeprecationWarning)
        import weasyprint
    # WeasyPrint logs each CSS property it does not support at WARNING; the template's CSS is known
    logging.getLogger("weasyprint").setLevel(logging.ERROR)
    logging.getLogger("fontTools").setLevel(logging.ERROR)
    return weasyprint.HTML(string=html, base_url=base_url).write_pdf()
