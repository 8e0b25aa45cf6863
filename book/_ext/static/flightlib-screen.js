/* The menu buttons of the book's header, made to work (sphinx-book-theme 1.3 beside
 * pydata-sphinx-theme 0.17). Both themes attach their handlers to the first element of class
 * primary-toggle (and secondary-toggle) in the page, which is pydata's navbar icon, hidden in
 * the book theme's layout; the button a reader sees, the book theme's header button, gets
 * none, so at 390 px it does not open the contents drawer and at 1280 px it does not collapse
 * the sidebar. Here every other button of the same class forwards its click to that first
 * one, so the themes' own behaviour runs: the drawer (a modal dialog) on a narrow screen, the
 * sidebar shown or hidden on a wide one. */
(function () {
  function forward(selector) {
    var buttons = document.querySelectorAll(selector);
    if (buttons.length < 2) { return; }
    var first = buttons[0];
    for (var k = 1; k < buttons.length; k++) {
      buttons[k].addEventListener("click", function (event) {
        event.preventDefault();
        event.stopPropagation();
        first.click();
      });
    }
  }
  function init() {
    forward(".primary-toggle");
    forward(".secondary-toggle");
  }
  if (document.readyState === "loading") {
    document.addEventListener("DOMContentLoaded", init);
  } else {
    init();
  }
})();
