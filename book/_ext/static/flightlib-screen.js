/* Two things for the screen: the full-size view of figures (below), and the menu buttons of
 * the book's header, made to work (sphinx-book-theme 1.3 beside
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
  /* Any figure at full size: a button under each figure of a cell's output (and under each
   * sweep, for the frame shown) opens it in a dialog at its natural size, scrolling where it
   * is wider than the window; Escape, the close button or a click outside the image closes
   * it and gives the focus back. */
  var dialog = null;
  function openFull(img, opener) {
    if (!dialog) {
      dialog = document.createElement("div");
      dialog.className = "flightlib-full";
      dialog.setAttribute("role", "dialog");
      dialog.setAttribute("aria-modal", "true");
      dialog.setAttribute("aria-label", "Figure at full size");
      dialog.innerHTML = '<button type="button" class="flightlib-full-close">Close</button>' +
        '<div class="flightlib-full-box"><img alt=""></div>';
      document.body.appendChild(dialog);
      dialog.addEventListener("click", function (event) {
        if (event.target.tagName !== "IMG") { close(); }
      });
      document.addEventListener("keydown", function (event) {
        if (event.key === "Escape" && dialog.classList.contains("open")) { close(); }
      });
    }
    var big = dialog.querySelector("img");
    big.src = img.src;
    big.alt = img.alt;
    dialog.opener = opener;
    dialog.classList.add("open");
    dialog.querySelector(".flightlib-full-close").focus();
  }
  function close() {
    dialog.classList.remove("open");
    if (dialog.opener) { dialog.opener.focus(); }
  }
  function addFullSize() {
    var images = document.querySelectorAll(".cell_output img, div.animation img");
    for (var k = 0; k < images.length; k++) {
      (function (img) {
        var button = document.createElement("button");
        button.type = "button";
        button.className = "flightlib-full-open";
        button.textContent = "Open the figure at full size";
        button.addEventListener("click", function () { openFull(img, button); });
        var holder = img.closest("div.animation") || img;
        holder.insertAdjacentElement("afterend", button);
      })(images[k]);
    }
  }
  function init() {
    forward(".primary-toggle");
    forward(".secondary-toggle");
    addFullSize();
  }
  if (document.readyState === "loading") {
    document.addEventListener("DOMContentLoaded", init);
  } else {
    init();
  }
})();
