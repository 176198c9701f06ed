/*
 * Offline support for the embedded ipywidgets of the HTML book.
 *
 * Loaded (by myst-nb's `nb_ipywidgets_js`, see _config.yml) before
 * require.js and @jupyter-widgets/html-manager's embed-amd.js, on the pages
 * that contain widget state only.
 *
 * 1. html-manager computes the URL of its bundled fonts from the require.js
 *    URL (`module.uri`) of each AMD module that embed-amd.js defines
 *    ("@jupyter-widgets/html-manager", ".../html-manager/dist/libembed-amd",
 *    "@jupyter-widgets/base", "@jupyter-widgets/controls", ...): the fonts
 *    are fetched from the directory of that URL, by default relative to the
 *    page. A require.js configuration object (read by require.js when it
 *    loads, since this script runs first) maps every one of these module
 *    ids into _static/html-manager/dist/ next to this script, where the
 *    fonts are. (With only "@jupyter-widgets/html-manager" mapped to
 *    _static/html-manager, the module of that exact id resolves to
 *    _static/html-manager.js and the FontAwesome fonts of a Dropdown were
 *    requested from _static/ -- HTTP 404, found by tests/browser.)
 *    The modules are all defined inside embed-amd.js, so none of these
 *    URLs is fetched.
 * 2. html-manager typesets widget labels with the MathJax 2 API
 *    (`MathJax.Hub.Queue(["Typeset", MathJax.Hub, el])`); the book uses
 *    MathJax 3, which has no `Hub`. A minimal `Hub.Queue` is installed once
 *    MathJax 3 is loaded and forwards to `MathJax.typesetPromise`.
 */
(function () {
  "use strict";
  var here = document.currentScript && document.currentScript.src;
  if (here) {
    var manager = new URL("html-manager", here).href;
    var dist = manager + "/dist/";
    // require.js uses the longest matching prefix of the module id.
    var paths = {
      "@jupyter-widgets/html-manager/dist": manager + "/dist",
      "@jupyter-widgets/html-manager": dist + "html-manager",
      "@jupyter-widgets/base": dist + "base",
      "@jupyter-widgets/base7": dist + "base7",
      "@jupyter-widgets/controls": dist + "controls",
      "@jupyter-widgets/controls7": dist + "controls7",
    };
    if (typeof window.require === "undefined") {
      window.require = { paths: paths };
    } else if (window.require.config) {
      window.require.config({ paths: paths });
    }
    window.__jupyter_widgets_assets_path__ = manager + "/dist/";
  }

  function typeset(element) {
    var MJ = window.MathJax;
    if (!MJ || typeof MJ.typesetPromise !== "function") {
      return;
    }
    var ready = (MJ.startup && MJ.startup.promise) || Promise.resolve();
    ready
      .then(function () {
        return MJ.typesetPromise(element ? [element] : undefined);
      })
      .catch(function (err) {
        console.warn("MathJax typesetting of a widget failed:", err);
      });
  }

  function install() {
    var MJ = window.MathJax;
    // Only patch the real MathJax 3 object (it has `version`), not the
    // configuration object that precedes it.
    if (!MJ || !MJ.version || MJ.Hub) {
      return;
    }
    MJ.Hub = {
      Queue: function () {
        for (var i = 0; i < arguments.length; i++) {
          var job = arguments[i];
          if (Array.isArray(job) && job[0] === "Typeset") {
            typeset(job[2]);
          } else if (typeof job === "function") {
            job();
          }
        }
      },
    };
  }

  install();
  document.addEventListener("DOMContentLoaded", install);
  window.addEventListener("load", install);
})();
