/*
 * Offline support for the embedded ipywidgets of the HTML book.
 *
 * Loaded (by myst-nb's `nb_ipywidgets_js`, see _config.yml) before
 * @jupyter-widgets/html-manager's embed.js, on the pages that contain widget
 * state only.
 *
 * 1. embed.js fetches its bundled fonts (FontAwesome of the widgets) from
 *    `window.__jupyter_widgets_assets_path__` when it is set: it is set here
 *    to _static/html-manager/dist/, next to this script, where the book
 *    keeps them (tests/browser report any request that fails).
 * 2. html-manager typesets widget labels with the MathJax 2 API
 *    (`MathJax.Hub.Queue(["Typeset", MathJax.Hub, el])`); the book uses
 *    MathJax 3, which has no `Hub`. A minimal `Hub.Queue` is installed once
 *    MathJax 3 is loaded and forwards to `MathJax.typesetPromise`.
 */
(function () {
  "use strict";
  var here = document.currentScript && document.currentScript.src;
  if (here) {
    window.__jupyter_widgets_assets_path__ = new URL("html-manager/dist/", here).href;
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
