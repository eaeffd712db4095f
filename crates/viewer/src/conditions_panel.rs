//! The conditions panel: the gait goal (stride, cadence), the ten body
//! parameters, and every MTU's weakness and contracture, searchable, grouped
//! by region (the joint of the unit's first function annotation) and
//! anatomical muscle, with a left/right link and a reset. Values are dragged
//! on sliders or typed in the number fields; the panel reports whether
//! anything changed so the app can send the new conditions at once.

use anatomy::footwear::{INSOLE_NAMES, INSOLE_RANGE};
use anatomy::{Anatomy, BODY_PARAMETERS, Side};
use csn_runtime::conditions::{CADENCE_RANGE, CONTRACTURE_RANGE, STRIDE_RANGE, WEAKNESS_RANGE};
use csn_runtime::{Conditions, Range};
use eframe::egui;
use std::collections::BTreeMap;

/// Units of one anatomical muscle.
struct MuscleGroup {
    muscle: String,
    units: Vec<usize>,
}

/// The editable conditions and the panel's state.
pub struct ConditionsEditor {
    /// The conditions being edited (what the simulation runs with once sent).
    pub conditions: Conditions,
    unit_names: Vec<String>,
    twins: Vec<Option<usize>>,
    /// Region name → muscles, in name order.
    regions: BTreeMap<String, Vec<MuscleGroup>>,
    /// Search text (matches unit, muscle or region names, case-insensitive).
    pub search: String,
    /// Apply a change to a unit to its left/right twin too.
    pub link_sides: bool,
}

fn slider(ui: &mut egui::Ui, label: &str, value: &mut f64, range: Range) -> bool {
    ui.horizontal(|ui| {
        let s = ui.add(
            egui::Slider::new(value, range.lo..=range.hi)
                .text(label)
                .fixed_decimals(3),
        );
        s.changed()
    })
    .inner
}

impl ConditionsEditor {
    /// An editor for `anatomy`'s units, starting from `conditions`.
    pub fn new(anatomy: &Anatomy, conditions: Conditions) -> ConditionsEditor {
        let mut regions: BTreeMap<String, BTreeMap<String, Vec<usize>>> = BTreeMap::new();
        for (i, u) in anatomy.units.iter().enumerate() {
            let region = u
                .functions
                .first()
                .map_or("other", |f| f.joint.name)
                .to_string();
            regions
                .entry(region)
                .or_default()
                .entry(u.muscle.clone())
                .or_default()
                .push(i);
        }
        let mut regions: BTreeMap<String, Vec<MuscleGroup>> = regions
            .into_iter()
            .map(|(r, ms)| {
                (
                    r,
                    ms.into_iter()
                        .map(|(muscle, units)| MuscleGroup { muscle, units })
                        .collect(),
                )
            })
            .collect();
        // Left units before right ones.
        for g in regions.values_mut().flatten() {
            g.units
                .sort_by_key(|&u| (anatomy.units[u].side != Side::Left, u));
        }
        let units = anatomy.muscles.units();
        ConditionsEditor {
            conditions,
            unit_names: units.iter().map(|u| u.name.clone()).collect(),
            twins: units.iter().map(|u| u.twin).collect(),
            regions,
            search: String::new(),
            link_sides: true,
        }
    }

    /// Names of the muscle units, in model order.
    pub fn unit_names(&self) -> &[String] {
        &self.unit_names
    }

    /// Sets weakness (`contracture` false) or contracture of unit `u`, and of its twin when linked.
    pub fn set_unit(&mut self, u: usize, contracture: bool, value: f64) {
        let mut targets = vec![u];
        if self.link_sides
            && let Some(t) = self.twins[u]
        {
            targets.push(t);
        }
        for t in targets {
            if contracture {
                self.conditions.contracture[t] = value;
            } else {
                self.conditions.weakness[t] = value;
            }
        }
    }

    /// Draws the gait and body section; true if a value changed.
    pub fn body_ui(&mut self, ui: &mut egui::Ui) -> bool {
        let mut changed = false;
        ui.label("Gait (ratios to the reference: 1.35 m stride, 110 steps/min)");
        changed |= slider(ui, "stride", &mut self.conditions.stride, STRIDE_RANGE);
        changed |= slider(ui, "cadence", &mut self.conditions.cadence, CADENCE_RANGE);
        ui.separator();
        ui.label("Body (segment ratios; the model is rescaled and retargeted in place)");
        for (p, v) in BODY_PARAMETERS
            .iter()
            .zip(self.conditions.body.values.iter_mut())
        {
            changed |= slider(ui, p.name.trim_start_matches("body."), v, p.range);
        }
        ui.label("Footwear (insole thickness under each foot, m)");
        for (name, t) in INSOLE_NAMES
            .iter()
            .zip(self.conditions.footwear.insole.iter_mut())
        {
            changed |= slider(ui, name.trim_start_matches("footwear."), t, INSOLE_RANGE);
        }
        changed
    }

    /// Draws the muscle section; true if a value changed.
    pub fn muscles_ui(&mut self, ui: &mut egui::Ui) -> bool {
        let mut changed = false;
        ui.horizontal(|ui| {
            ui.label("search");
            ui.text_edit_singleline(&mut self.search);
        });
        ui.horizontal(|ui| {
            ui.checkbox(&mut self.link_sides, "link left/right");
            if ui.button("reset muscles").clicked() {
                self.conditions.weakness.iter_mut().for_each(|w| *w = 1.0);
                self.conditions
                    .contracture
                    .iter_mut()
                    .for_each(|c| *c = 1.0);
                changed = true;
            }
        });
        let needle = self.search.to_lowercase();
        let mut edits: Vec<(usize, bool, f64)> = vec![];
        for (region, groups) in &self.regions {
            let matches = |g: &MuscleGroup| {
                needle.is_empty()
                    || region.contains(&needle)
                    || g.muscle.to_lowercase().contains(&needle)
                    || g.units
                        .iter()
                        .any(|&u| self.unit_names[u].to_lowercase().contains(&needle))
            };
            let shown: Vec<&MuscleGroup> = groups.iter().filter(|g| matches(g)).collect();
            if shown.is_empty() {
                continue;
            }
            let altered = shown
                .iter()
                .flat_map(|g| &g.units)
                .filter(|&&u| {
                    self.conditions.weakness[u] != 1.0 || self.conditions.contracture[u] != 1.0
                })
                .count();
            let title = if altered > 0 {
                format!(
                    "{region} ({} muscles, {altered} units changed)",
                    shown.len()
                )
            } else {
                format!("{region} ({} muscles)", shown.len())
            };
            egui::CollapsingHeader::new(title)
                .id_salt(region)
                .default_open(!needle.is_empty())
                .show(ui, |ui| {
                    for g in shown {
                        egui::CollapsingHeader::new(&g.muscle)
                            .id_salt((region, &g.muscle))
                            .default_open(!needle.is_empty())
                            .show(ui, |ui| {
                                for &u in &g.units {
                                    ui.label(&self.unit_names[u]);
                                    let (mut w, mut c) = (
                                        self.conditions.weakness[u],
                                        self.conditions.contracture[u],
                                    );
                                    if slider(ui, "weakness", &mut w, WEAKNESS_RANGE) {
                                        edits.push((u, false, w));
                                    }
                                    if slider(ui, "contracture", &mut c, CONTRACTURE_RANGE) {
                                        edits.push((u, true, c));
                                    }
                                }
                            });
                    }
                });
        }
        for (u, contracture, v) in edits {
            self.set_unit(u, contracture, v);
            changed = true;
        }
        changed
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn linked_edits_reach_the_twin_and_regions_cover_every_unit() {
        let a = Anatomy::shipped().unwrap();
        let mut e = ConditionsEditor::new(&a, Conditions::healthy(a.units.len()));
        let n: usize = e.regions.values().flatten().map(|g| g.units.len()).sum();
        assert_eq!(n, a.units.len());
        let l = a.muscles.unit_index("L_soleus_1").unwrap();
        let r = a.muscles.unit_index("R_soleus_1").unwrap();
        e.set_unit(l, false, 0.4);
        assert_eq!(
            (e.conditions.weakness[l], e.conditions.weakness[r]),
            (0.4, 0.4)
        );
        e.link_sides = false;
        e.set_unit(r, true, 0.7);
        assert_eq!(
            (e.conditions.contracture[l], e.conditions.contracture[r]),
            (1.0, 0.7)
        );
    }
}
