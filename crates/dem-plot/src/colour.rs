//! Colours, the series palette and the colour maps of the field plots.

use plotters::prelude::{Color, ColorMap, DerivedColorMap, RGBColor, ViridisRGB};

/// A colour, 8 bits per channel.
///
/// ```
/// use dem_plot::Colour;
/// assert_eq!(Colour::rgb(255, 0, 16).hex(), "#ff0010");
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Colour {
    /// Red.
    pub r: u8,
    /// Green.
    pub g: u8,
    /// Blue.
    pub b: u8,
}

impl Colour {
    /// The colour (r, g, b).
    pub const fn rgb(r: u8, g: u8, b: u8) -> Self {
        Self { r, g, b }
    }

    /// Black.
    pub const BLACK: Self = Self::rgb(0, 0, 0);
    /// The dark red of cracks.
    pub const CRACK: Self = Self::rgb(0xb0, 0x10, 0x10);
    /// The pale grey of a specimen under its cracks.
    pub const PALE: Self = Self::rgb(0xe4, 0xe4, 0xe4);
    /// The grey of outlines and walls.
    pub const GREY: Self = Self::rgb(0x44, 0x44, 0x44);

    /// `#rrggbb`.
    pub fn hex(self) -> String {
        format!("#{:02x}{:02x}{:02x}", self.r, self.g, self.b)
    }

    /// The colour written `#rrggbb` (or `rrggbb`, either case); `None` for anything else.
    ///
    /// ```
    /// use dem_plot::Colour;
    /// assert_eq!(Colour::from_hex("#1B2631"), Some(Colour::rgb(0x1b, 0x26, 0x31)));
    /// assert_eq!(Colour::from_hex("d6dbdf"), Some(Colour::rgb(0xd6, 0xdb, 0xdf)));
    /// assert_eq!(Colour::from_hex("#12345"), None);
    /// assert_eq!(Colour::from_hex("#12345g"), None);
    /// ```
    pub fn from_hex(text: &str) -> Option<Self> {
        let h = text.strip_prefix('#').unwrap_or(text);
        if h.len() != 6 || !h.is_ascii() {
            return None;
        }
        let channel = |k: usize| u8::from_str_radix(&h[k..k + 2], 16).ok();
        Some(Self::rgb(channel(0)?, channel(2)?, channel(4)?))
    }

    /// The colour of series `k` of a chart: [`PALETTE`], over again after its end.
    ///
    /// ```
    /// use dem_plot::{Colour, PALETTE};
    /// assert_eq!(Colour::series(0), PALETTE[0]);
    /// assert_eq!(Colour::series(PALETTE.len() + 1), PALETTE[1]);
    /// ```
    pub fn series(k: usize) -> Self {
        PALETTE[k % PALETTE.len()]
    }

    pub(crate) fn rgb_color(self) -> RGBColor {
        RGBColor(self.r, self.g, self.b)
    }
}

impl From<RGBColor> for Colour {
    fn from(c: RGBColor) -> Self {
        let (r, g, b) = c.rgb();
        Self { r, g, b }
    }
}

/// The colours of chart series, in order (the "tab10" colours).
pub const PALETTE: [Colour; 8] = [
    Colour::rgb(0x1f, 0x77, 0xb4),
    Colour::rgb(0xd6, 0x27, 0x28),
    Colour::rgb(0x2c, 0xa0, 0x2c),
    Colour::rgb(0x94, 0x67, 0xbd),
    Colour::rgb(0xff, 0x7f, 0x0e),
    Colour::rgb(0x17, 0xbe, 0xcf),
    Colour::rgb(0x8c, 0x56, 0x4b),
    Colour::rgb(0xe3, 0x77, 0xc2),
];

/// How a scalar field is turned into colours: the maps of plotters.
///
/// ```
/// use dem_plot::{Colour, ColourMap};
/// // The ends of the range get the ends of the map; values outside are clamped.
/// assert_eq!(ColourMap::CoolWarm.colour(0.0, 0.0, 1.0), Colour::rgb(0x3b, 0x4c, 0xc0));
/// assert_eq!(ColourMap::CoolWarm.colour(7.0, 0.0, 1.0), Colour::rgb(0xb4, 0x04, 0x26));
/// assert_eq!(ColourMap::Viridis.colour(0.5, 0.0, 1.0), ColourMap::Viridis.colour(1.5, 1.0, 2.0));
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum ColourMap {
    /// Dark blue through green to yellow: perceptually uniform, for magnitudes
    /// (speeds, displacements, damage).
    #[default]
    Viridis,
    /// Blue through white to red: for signed fields around zero (a stress, a rotation).
    CoolWarm,
    /// White to black.
    Greys,
}

impl ColourMap {
    /// The colour of `value` in the range [`lo`, `hi`] (clamped to it; `lo` for a range
    /// of zero width or a value that is not a number).
    pub fn colour(self, value: f64, lo: f64, hi: f64) -> Colour {
        let t = if hi > lo && value.is_finite() {
            ((value - lo) / (hi - lo)).clamp(0.0, 1.0)
        } else {
            0.0
        };
        match self {
            Self::Viridis => ViridisRGB::get_color(t).into(),
            Self::CoolWarm => DerivedColorMap::new(&[
                RGBColor(0x3b, 0x4c, 0xc0),
                RGBColor(0xdd, 0xdd, 0xdd),
                RGBColor(0xb4, 0x04, 0x26),
            ])
            .get_color(t)
            .into(),
            Self::Greys => DerivedColorMap::new(&[RGBColor(255, 255, 255), RGBColor(0, 0, 0)])
                .get_color(t)
                .into(),
        }
    }
}
