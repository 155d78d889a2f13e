// Render the equations that pymdownx.arithmatex marked (\( ... \) inline, \[ ... \] display)
// with the KaTeX copy served by this site (vendor/katex), so no network is needed.
document.addEventListener("DOMContentLoaded", function () {
  document.querySelectorAll(".arithmatex").forEach(function (el) {
    renderMathInElement(el, {
      delimiters: [
        { left: "\\(", right: "\\)", display: false },
        { left: "\\[", right: "\\]", display: true },
      ],
      throwOnError: false,
    });
  });
});
