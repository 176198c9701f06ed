# Jupyter Book 1.x configuration (built from the repository root with
# `jupyter-book build . -W -n --keep-going`; see the Makefile).
title: "Analytical determination of the attack transient in a clarinet with time-varying blowing pressure"
# Footer: "By <author>" then "© Copyright <copyright>." -- the article is
# credited to its authors and year, this edition separately.
author: "André Almeida, Baptiste Bergeot, Christophe Vergez and Bruno Gazengel (article, 2015). Executable edition: the clarinet_core contributors (2026)"
copyright: "2026, the clarinet_core contributors (executable edition)"
logo: ""

# Only the pages listed in _toc.yml are part of the book.
only_build_toc_files: true
exclude_patterns:
  - _build
  - .venv
  - venv
  - node_modules
  - tests
  - benchmarks
  - clarinet_core
  - docs
  - README.md
  - "book/_assets"
  - "book/_js"
  - "book/_ext"
  - "**.ipynb_checkpoints"
  - ".pytest_cache"
  - ".hypothesis"
  - ".jupyter_cache"
  - "*.egg-info"
  - Thumbs.db
  - .DS_Store

# The executed chapters are kept in a jupyter-cache: `make test` fills it
# with nbval's run (each chapter executed once); a plain `make html` empties it
# first (Makefile, NB_CACHE), so it never shows outputs of an older package.
execute:
  execute_notebooks: cache
  cache: _build/.jupyter_cache
  timeout: 600
  allow_errors: false
  stderr_output: show
  run_in_temp: false

parse:
  myst_enable_extensions:
    - amsmath
    - colon_fence
    - deflist
    - dollarmath
    - substitution
  myst_dmath_double_inline: true

bibtex_bibfiles:
  - references.bib

html:
  # Without an icon every browser requests /favicon.ico (HTTP 404, a
  # console error on every page; found by tests/browser).
  favicon: book/_js/favicon.svg
  use_multitoc_numbering: true
  home_page_in_navbar: true
  use_repository_button: false
  use_issues_button: false
  use_edit_page_button: false
  extra_footer: ""
  baseurl: ""
  comments:
    hypothesis: false
    utterances: false

# No launch buttons: the book is fully offline (see README.md).
launch_buttons:
  notebook_interface: jupyterlab
  binderhub_url: ""
  jupyterhub_url: ""
  thebe: false
  colab_url: ""
  deepnote_url: ""

latex:
  latex_engine: xelatex

sphinx:
  recursive_update: false
  # The API reference (book/api/): autodoc reads the docstrings of
  # clarinet_core, napoleon their numpy-style sections, autosummary the
  # tables of the top-level names. Listed here and in `extensions` below
  # (that list replaces Jupyter Book's default one).
  extra_extensions:
    - sphinx.ext.autodoc
    - sphinx.ext.autosummary
    - sphinx.ext.napoleon
  # book/_ext/edition_bibliography.py: author-year labels for the reference
  # list and the matching citation style (see bibtex_* below).
  local_extensions:
    edition_bibliography: book/_ext
    article_numbers: book/_ext
    api_reference: book/_ext
    explorer_frames: book/_ext
    lazy_images: book/_ext
    page_sounds: book/_ext
  config:
    # book/_root/index.html: the landing page at the site root, a redirect to
    # book/index.html with an empty inline icon, so that it requests nothing
    # (Jupyter Book's own stub made browsers ask for /favicon.ico: a 404 in CI)
    html_extra_path:
      - book/_root
    # Jupyter Book's default extension list minus `sphinx_thebe` (it puts a
    # CDN URL, in an inline script emitted twice, into every page) and
    # `sphinx.ext.intersphinx` (network). `sphinx_multitoc_numbering` is
    # appended by Jupyter Book because of `use_multitoc_numbering`.
    extensions:
      - sphinx_togglebutton
      - sphinx_copybutton
      - myst_nb
      - jupyter_book
      - sphinx_comments
      - sphinx_external_toc
      - sphinx_design
      - sphinx_book_theme
      - sphinxcontrib.bibtex
      - edition_bibliography   # book/_ext (local_extensions above)
      - article_numbers        # book/_ext: "Eq. (24) of the article" under the book's equations
      - sphinx.ext.autodoc     # the API reference (book/api/), from the docstrings
      - sphinx.ext.autosummary
      - sphinx.ext.napoleon
      - api_reference          # book/_ext: links to re-exported names (clarinet_core.gamma_st)
      - explorer_frames        # book/_ext: the explorers' pictures and sounds, into _static/
      - lazy_images            # book/_ext: figures fetched when a reader scrolls near them
      - page_sounds            # book/_ext: the chapters' sounds as Ogg Vorbis files
    # API reference: members in the order of the source, numpy-style
    # sections (Parameters, Returns...) as field lists whose types are plain
    # text (no cross-reference to numpy's or mpmath's classes: the book is
    # offline, without intersphinx); the signatures are shown without type
    # hints, which the Parameters sections state.
    autodoc_member_order: bysource
    # a signature names the function alone: its module is the section's title
    add_module_names: false
    autodoc_typehints: none
    autosummary_generate: false
    napoleon_google_docstring: false
    napoleon_numpy_docstring: true
    napoleon_use_param: false
    napoleon_use_rtype: false
    # "Attributes" of a class as a field list, like "Parameters" (names such as
    # "n_onset, gamma_onset : int, float" stay one entry)
    napoleon_custom_sections:
      - [Attributes, params_style]
    # Author-year everywhere: the list is labelled "Bergeot et al., 2013a"
    # (a/b when two entries would share a label) and sorted by author and
    # year, and `{cite}` prints the same label in round brackets. Both
    # styles are registered by book/_ext/edition_bibliography.py.
    bibtex_reference_style: edition_author_year
    bibtex_default_style: edition_author_year
    # Notebook execution: any failing cell fails the build.
    nb_execution_raise_on_error: true
    nb_execution_show_tb: true
    nb_execution_timeout: 600
    nb_merge_streams: true
    numfig: true
    # Offline assets (generated into book/_assets/ by `make assets`, copied
    # to _build/html/_static/). Paths are relative to _static/.
    html_static_path:
      - book/_assets
      - book/_js
    # Reading layout (scroll affordances, ledger table, dark mode...).
    html_css_files:
      - edition.css
    # Keeps "." or "," with the inline formula before it (book/_js).
    html_js_files:
      - math-punctuation.js
    mathjax_path: mathjax/es5/tex-mml-chtml.js
    # MathJax 3 numbers \begin{equation} environments (AMS style); `$...$`
    # is also recognised so that ipywidgets labels such as "$\gamma$" are
    # typeset (Markdown math is converted to \(...\) by MyST anyway).
    mathjax3_config:
      tex:
        tags: ams
        inlineMath: [["\\(", "\\)"], ["$", "$"]]
    # html-manager's embed.js (1.9 MB; the built-in widgets, without
    # require.js) rather than embed-amd.js (3.6 MB; it also carries the
    # widgets of ipywidgets 7, which the book does not use). Deferred (run in
    # this order once the page is parsed), so that the page paints before
    # the widget manager has arrived; the manager renders the widgets on the
    # window's load event, which waits for them.
    nb_ipywidgets_js:
      offline-widgets-shim.js: {defer: defer}
      html-manager/dist/embed.js: {defer: defer}
    # Colour mode of the theme (pydata-sphinx-theme reads it from
    # html_context; without it the page logs "invalid theme mode"): "auto"
    # follows the reader's OS preference (prefers-color-scheme) until the
    # reader picks a mode with the theme button.
    html_context:
      default_mode: auto
    html_theme_options:
      search_bar_text: "Search this book..."
      # One search field: the one of the primary sidebar (desktop) and the
      # search button of the article header (phones); the header navbar of
      # pydata-sphinx-theme would add a second field on desktop.
      navbar_persistent: []
      pygment_light_style: tango
      pygment_dark_style: monokai
      use_download_button: true
      use_fullscreen_button: true
      use_repository_button: false
      use_issues_button: false
      use_edit_page_button: false
      home_page_in_toc: true
      show_toc_level: 2
      launch_buttons:
        thebe: false
        binderhub_url: ""
        jupyterhub_url: ""
        colab_url: ""
        deepnote_url: ""
