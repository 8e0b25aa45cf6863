"""Text alternatives for an explorer's static sweep: the frame's ``alt`` and the slider's label."""

from __future__ import annotations

import re

__all__ = ["accessible_animation", "figure_description", "plain"]


def plain(text: str) -> str:
    """Mathtext in a matplotlib label as plain text for a screen reader ("$\\omega$" -> "ω")."""
    greek = {"alpha": "α", "beta": "β", "gamma": "γ", "delta": "δ", "epsilon": "ε", "zeta": "ζ",
             "eta": "η", "theta": "θ", "lambda": "λ", "mu": "μ", "nu": "ν", "xi": "ξ", "pi": "π",
             "rho": "ρ", "sigma": "σ", "tau": "τ", "phi": "φ", "chi": "χ", "psi": "ψ",
             "omega": "ω", "Delta": "Δ", "Lambda": "Λ", "Phi": "Φ", "Psi": "Ψ", "Omega": "Ω",
             "Sigma": "Σ", "cdots": "...", "bullet": "•", "infty": "∞", "log": "log"}
    text = re.sub(r"\\([A-Za-z]+)", lambda m: greek.get(m.group(1), m.group(1)), text)
    text = text.replace("$", "").replace("{", "").replace("}", "")
    return " ".join(text.split())


def figure_description(figure) -> str:
    """A text alternative made from the panels of ``figure``: title, y against x label."""
    panels = []
    for ax in figure.axes:
        if not ax.get_visible():
            continue
        what = " against ".join(plain(t) for t in (ax.get_ylabel(), ax.get_xlabel()) if t)
        heading = plain(ax.get_title())
        text = f"{heading}: {what}" if heading and what else heading or what
        if text:
            panels.append(text)
    if not panels:
        return "Explorer figure"
    count = "one panel" if len(panels) == 1 else f"{len(panels)} panels"
    return f"Explorer figure, {count}: " + "; ".join(panels)


def accessible_animation(html: str, description: str, label: str, settings: list[str]) -> str:
    """Give matplotlib's ``to_jshtml`` animation a text alternative and a labelled slider that
    shows its value.

    The frame image gets ``alt`` = ``description`` plus the setting it shows, kept current by
    a small script as the frame changes; the range input gets ``aria-label`` = ``label`` and an
    ``aria-valuetext`` naming the setting, and an ``<output>`` beside it shows the setting.
    """
    import html as html_lib
    import json

    found = re.search(r'<img id="(_anim_img[0-9a-f]+)"', html)
    slider = re.search(r'<input id="(_anim_slider[0-9a-f]+)"', html)
    if found is None or slider is None:  # pragma: no cover - a changed matplotlib template
        raise RuntimeError("matplotlib's animation template has no frame image or slider")
    alts = [f"{description} (shown at {s}; frame {k + 1} of {len(settings)})"
            for k, s in enumerate(settings)]
    esc = html_lib.escape
    html = html.replace(found.group(0), f'{found.group(0)} alt="{esc(alts[0])}"', 1)
    html = html.replace(slider.group(0), f'{slider.group(0)} aria-label="{esc(label)}" '
                        f'aria-valuetext="{esc(settings[0])}"', 1)
    end = html.index(">", html.index(slider.group(0))) + 1    # the slider's tag ends here
    # the id ends in "_" before the uuid, so nbval-sanitize's 32-hex match takes the uuid alone
    value_id = slider.group(1).replace("_anim_slider", "_flightlib_value_")
    html = (html[:end] + f'\n    <output id="{value_id}" class="flightlib-sweep-value" '
            f'for="{slider.group(1)}">{esc(settings[0])}</output>' + html[end:])
    script = (
        "<script>(function() {\n"
        f"  var img = document.getElementById({json.dumps(found.group(1))});\n"
        f"  var slider = document.getElementById({json.dumps(slider.group(1))});\n"
        f"  var value = document.getElementById({json.dumps(value_id)});\n"
        f"  var alts = {json.dumps(alts)};\n  var settings = {json.dumps(settings)};\n"
        "  function sync() {\n    var k = parseInt(slider.value) || 0;\n"
        "    if (k >= 0 && k < alts.length) {\n      img.alt = alts[k];\n"
        "      slider.setAttribute('aria-valuetext', settings[k]);\n"
        "      if (value) { value.textContent = settings[k]; }\n    }\n  }\n"
        "  if (img && slider) {\n"
        "    new MutationObserver(sync).observe(img, {attributes: true, "
        "attributeFilter: ['src']});\n"
        "    slider.addEventListener('input', sync);\n  }\n"
        "})();</script>\n")
    return html + script
