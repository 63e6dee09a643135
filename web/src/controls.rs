//! The page's panel: HTML inputs read into a scene. A typed value is refused, with a message that
//! names the field, unless it is a finite number that the library's own validation accepts
//! (the same ranges as a preset file); the sky keeps the last scene that was accepted.

use skydome::astro::UtcTime;
use skydome::lut::Method;
use skydome::preset::Preset;
use skydome::quality::Quality;
use skydome::SkyParams;
use wasm_bindgen::JsCast;
use web_sys::{Document, HtmlInputElement, HtmlSelectElement};

/// The typed fields: the input's id and the preset field it sets (the name errors use).
pub const NUMBERS: &[(&str, &str)] = &[
    ("sun-zenith", "sun.zenith"),
    ("sun-azimuth", "sun.azimuth"),
    ("latitude", "sun.latitude"),
    ("longitude", "sun.longitude"),
    ("turbidity", "atmosphere.turbidity"),
    ("cover", "clouds.cover"),
    ("thickness", "clouds.thickness"),
    ("wind", "clouds.wind_speed"),
    ("exposure", "render.exposure_ev"),
    ("clock", "clock"),
];

/// A clock over a dated scene.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Clock {
    /// The date it starts from.
    pub start: UtcTime,
    /// Where, degrees north and east.
    pub latitude: f64,
    /// See [`Self::latitude`].
    pub longitude: f64,
    /// Scene hours per second of the page's time.
    pub hours_per_second: f64,
}

impl Clock {
    /// The instant `seconds` after the clock started.
    #[must_use]
    pub fn at(&self, seconds: f64) -> UtcTime {
        UtcTime {
            hours: self.start.hours + seconds * self.hours_per_second,
            ..self.start
        }
    }
}

/// The other inputs the scene reads, by id.
pub const SELECTS: &[&str] = &["preset", "sun-mode", "method"];

/// The method select's first option: the method the scene's error budget picks
/// (`Quality::Auto`).
const AUTO: &str = "auto";

/// Checkboxes, by id.
pub const CHECKBOXES: &[&str] = &["auto-exposure"];
/// The date input (ISO 8601, with `sun-mode` = date).
pub const DATE: &str = "date";

/// The panel's inputs in the page.
pub struct Panel {
    doc: Document,
}

impl Panel {
    /// The panel of `doc`; fails if an input is missing from the page.
    pub fn new(doc: Document) -> Result<Self, String> {
        let panel = Self { doc };
        for (id, _) in NUMBERS {
            panel.input(id)?;
        }
        for id in SELECTS {
            panel.select(id)?;
        }
        for id in CHECKBOXES.iter().chain([&DATE]) {
            panel.input(id)?;
        }
        let methods = panel.select("method")?;
        for name in std::iter::once(AUTO).chain(Method::ALL.iter().map(|m| m.name())) {
            let option = panel.doc.create_element("option").map_err(js_error)?;
            option.set_text_content(Some(name));
            methods.append_child(&option).map_err(js_error)?;
        }
        let presets = panel.select("preset")?;
        for (name, _) in skydome::preset::BUILTIN {
            let option = panel.doc.create_element("option").map_err(js_error)?;
            option.set_text_content(Some(name));
            presets.append_child(&option).map_err(js_error)?;
        }
        Ok(panel)
    }

    fn element<T: JsCast>(&self, id: &str) -> Result<T, String> {
        self.doc
            .get_element_by_id(id)
            .and_then(|e| e.dyn_into::<T>().ok())
            .ok_or_else(|| format!("the page has no input #{id}"))
    }

    /// The text or checkbox input `id`.
    pub fn input(&self, id: &str) -> Result<HtmlInputElement, String> {
        self.element(id)
    }

    /// The select `id`.
    pub fn select(&self, id: &str) -> Result<HtmlSelectElement, String> {
        self.element(id)
    }

    /// The number typed into `id` (for `field`): refused if empty or not finite.
    fn number(&self, id: &str, field: &str) -> Result<f64, String> {
        let text = self.input(id)?.value();
        let text = text.trim();
        if text.is_empty() {
            return Err(format!("{field}: empty; type a number"));
        }
        text.parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| format!("{field}: `{text}` is not a finite number"))
    }

    /// A float field, refused if it does not fit an f32 (the renderer's precision).
    fn number_f32(&self, id: &str, field: &str) -> Result<f32, String> {
        let v = self.number(id, field)?;
        let narrow = v as f32;
        if narrow.is_finite() {
            Ok(narrow)
        } else {
            Err(format!(
                "{field}: {v} is beyond the range of the renderer's floats"
            ))
        }
    }

    /// The preset the panel starts from.
    fn preset(&self) -> Result<Preset, String> {
        Preset::builtin(&self.select("preset")?.value()).map_err(|e| e.to_string())
    }

    /// The scene the panel describes, checked field by field; or what is wrong with it.
    pub fn scene(&self) -> Result<SkyParams, String> {
        let field = |id: &str| {
            NUMBERS
                .iter()
                .find(|(i, _)| *i == id)
                .map_or_else(|| id.to_string(), |(_, f)| (*f).to_string())
        };
        let num = |id: &str| self.number(id, &field(id));
        let num32 = |id: &str| self.number_f32(id, &field(id));
        let mut p = self.preset()?;
        p.sun.zenith = num("sun-zenith")?;
        p.sun.azimuth = num("sun-azimuth")?;
        p.sun.latitude = num("latitude")?;
        p.sun.longitude = num("longitude")?;
        p.sun.date = match self.select("sun-mode")?.value().as_str() {
            "date" => Some(self.input(DATE)?.value().trim().to_string()),
            _ => None,
        };
        // 0 turns Preetham's turbidity off (the atmosphere's own Mie scattering is used).
        let turbidity = num("turbidity")?;
        p.atmosphere.turbidity = (turbidity != 0.0).then_some(turbidity);
        match self.select("method")?.value().as_str() {
            // The preset's budget, or the default one.
            AUTO => {
                if p.render.quality == Quality::Fixed {
                    p.render.quality = Quality::default();
                }
            }
            name => {
                p.render.lut.method = Method::from_name(name).map_err(|e| e.to_string())?;
                p.render.quality = Quality::Fixed;
            }
        }
        p.clouds.cover = num32("cover")?;
        p.clouds.thickness = num32("thickness")?;
        p.clouds.wind_speed = num32("wind")?;
        p.render.exposure_ev = num32("exposure")?;
        p.render.auto_exposure = self.input("auto-exposure")?.checked();
        p.validate().map_err(|e| e.to_string())?;
        SkyParams::from_preset(&p).map_err(|e| e.to_string())
    }

    /// The clock the panel runs over a dated scene (sun, moon and stars move on `hours_per_second`
    /// from its date), or None: angles, or a clock of 0.
    pub fn clock(&self) -> Result<Option<Clock>, String> {
        let hours_per_second = self.number("clock", "clock")?;
        if !(0.0..=24.0).contains(&hours_per_second) {
            return Err(format!(
                "clock: {hours_per_second} hours a second; allowed 0 (stopped) to 24"
            ));
        }
        if hours_per_second == 0.0 || self.select("sun-mode")?.value() != "date" {
            return Ok(None);
        }
        let date = self.input(DATE)?.value();
        let start = UtcTime::parse_iso8601(date.trim()).map_err(|e| format!("sun.date = {e}"))?;
        Ok(Some(Clock {
            start,
            latitude: self.number("latitude", "sun.latitude")?,
            longitude: self.number("longitude", "sun.longitude")?,
            hours_per_second,
        }))
    }

    /// Fills every input from the selected preset.
    pub fn show_preset(&self) -> Result<(), String> {
        let p = self.preset()?;
        // Each number as its own type prints it (an f32's 0.3, not its f64 widening).
        let set = |id: &str, v: &dyn std::fmt::Display| -> Result<(), String> {
            self.input(id)?.set_value(&v.to_string());
            Ok(())
        };
        set("sun-zenith", &p.sun.zenith)?;
        set("sun-azimuth", &p.sun.azimuth)?;
        set("latitude", &p.sun.latitude)?;
        set("longitude", &p.sun.longitude)?;
        set("turbidity", &p.atmosphere.turbidity.unwrap_or(0.0))?;
        set("cover", &p.clouds.cover)?;
        set("thickness", &p.clouds.thickness)?;
        set("wind", &p.clouds.wind_speed)?;
        set("exposure", &p.render.exposure_ev)?;
        self.input("auto-exposure")?
            .set_checked(p.render.auto_exposure);
        let method = match p.render.quality {
            Quality::Auto { .. } => AUTO,
            Quality::Fixed => p.render.lut.method.name(),
        };
        self.select("method")?.set_value(method);
        let mode = if p.sun.date.is_some() {
            "date"
        } else {
            "angles"
        };
        self.select("sun-mode")?.set_value(mode);
        if let Some(d) = &p.sun.date {
            self.input(DATE)?.set_value(d);
        }
        Ok(())
    }

    /// Marks the input that `message` names as invalid, and clears the others.
    pub fn mark(&self, message: Option<&str>) {
        let named = message.and_then(named_field);
        for (id, field) in NUMBERS {
            if let Ok(input) = self.input(id) {
                let bad = named == Some(*field);
                let _ = input.class_list().toggle_with_force("invalid", bad);
            }
        }
        if let Ok(input) = self.input(DATE) {
            let bad = named == Some("sun.date");
            let _ = input.class_list().toggle_with_force("invalid", bad);
        }
    }

    /// Turns every input of the panel off: nothing can be drawn.
    pub fn disable(doc: &Document) {
        let Ok(inputs) = doc.query_selector_all("input, select, button") else {
            return;
        };
        for i in 0..inputs.length() {
            if let Some(e) = inputs
                .item(i)
                .and_then(|n| n.dyn_into::<web_sys::Element>().ok())
            {
                let _ = e.set_attribute("disabled", "");
            }
        }
    }
}

/// The field an error message is about: every message the panel shows starts with it
/// (`sun.zenith = 95 is out of range…`, `sun.date = …: …`, `clouds.cover: empty…`), and a
/// message may name other fields further on (in what it allows), which are not marked.
#[must_use]
pub fn named_field(message: &str) -> Option<&str> {
    let end = message.find([' ', ':', '=']).unwrap_or(message.len());
    let field = &message[..end];
    let known = NUMBERS.iter().any(|(_, f)| *f == field) || field == "sun.date";
    known.then_some(field)
}

#[cfg(test)]
mod tests {
    use super::named_field;

    #[test]
    fn a_message_marks_the_field_it_starts_with_only() {
        assert_eq!(
            named_field(
                "sun.zenith = 95.0 is out of range: allowed 0 <= x <= 90 unless clouds.cover"
            ),
            Some("sun.zenith")
        );
        assert_eq!(
            named_field("sun.date = 2024-06-21T10:00+NaN: the zone offset must be ±hh"),
            Some("sun.date")
        );
        assert_eq!(
            named_field("clouds.cover: empty; type a number"),
            Some("clouds.cover")
        );
        assert_eq!(
            named_field("render.exposure_ev"),
            Some("render.exposure_ev")
        );
        // A field that only appears inside the message, or no field at all, marks nothing.
        assert_eq!(named_field("the renderer refused sun.zenith"), None);
        assert_eq!(named_field("sun.zenithal = 3"), None);
        assert_eq!(named_field(""), None);
    }
}

/// A JavaScript exception as text.
pub fn js_error(e: wasm_bindgen::JsValue) -> String {
    e.as_string()
        .or_else(|| js_sys::JSON::stringify(&e).ok().and_then(|s| s.as_string()))
        .unwrap_or_else(|| format!("{e:?}"))
}
