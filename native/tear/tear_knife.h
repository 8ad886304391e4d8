// tear_knife.h - the knife a tear cuts with: from the crack tip loaded most
// (loaded_tip_knife), and with its ends fitted inside their faces
// (fit_tear_ends). The new crack itself comes from find_new_tear.
//
// In:  ClothState (#F by 3 faces, #V rest positions), the live crack tips
//      (CrackTips, kSlots slots), the vertices the tethers hold (Held), the
//      strain a tip must pass (tear_strain) and a crack's step (a mean edge).
// Out: a two-point Knife in the rest shape from a vertex (start_vertex), or
//      a slit with two free ends; the tip's slot.
#pragma once

#include "core/cloth_state.h"
#include "remesh/crack_tips.h"
#include "remesh/knife.h"
#include "tear/find_tear.h"
#include "tear/tear_end.h"

namespace tc {

// The crack tip loaded most past tear_strain, as a knife from its vertex
// along its tear line, one step long; false if none is. One read of the
// kSlots loads (a host sync).
template <class Ex>
bool loaded_tip_knife(Ex& ex, const ClothState& st, const CrackTips& tips, Held held, float tear_strain, float step,
                      Knife& knife, int& slot) {
    Array<TipLoad> loads(ex.memory(), CrackTips::kSlots);
    tip_loads(ex, st, tips.slots(), CrackTips::kSlots, held, loads.data());
    const std::vector<TipLoad> h = loads.to_vector();
    float best = tear_strain;
    slot = -1;
    for (uint32_t s = 0; s < CrackTips::kSlots; ++s)
        if (tips.live(s) && h[s].stretch > best) {
            best = h[s].stretch;
            slot = int(s);
        }
    if (slot < 0) return false;
    const TipLoad& t = h[slot];
    const vec3 pts[2] = {t.at, t.at + t.line * step};
    knife = knife_from_blade(pts, 2, t.normal * step);
    knife.start_vertex = t.vertex;
    return true;
}

// A crack from a vertex ends where tear_end says, about a step on; a new
// slit inside the cloth has two free ends, each fitted so from its centre
// half a step on either side (a slit end a hair from an edge crossing of its
// own made a 9.45 degree face by the border of cloth_9022). Two host reads
// for a slit, one for a crack from a vertex.
template <class Ex>
void fit_tear_ends(Ex& ex, const ClothState& st, Knife& knife) {
    const vec3 start = knife.given.front(), ahead = knife.given.back() - start;
    const vec3 blade = (knife.b[0] - knife.a[0]) * 0.5f;
    const float step = length(ahead), bl = length(blade);
    if (!(step > 0.0f) || !(bl > 0.0f)) return;
    const vec3 dir = ahead * (1.0f / step), normal = blade * (1.0f / bl);
    const uint32_t from = knife.start_vertex;
    vec3 pts[2] = {start, vec3{}};
    if (from != kNone) {
        pts[1] = tear_end(ex, st, start, dir, normal, step);
    } else {
        const vec3 centre = start + ahead * 0.5f;
        pts[0] = tear_end(ex, st, centre, dir * -1.0f, normal, 0.5f * step);
        pts[1] = tear_end(ex, st, centre, dir, normal, 0.5f * step);
    }
    knife = knife_from_blade(pts, 2, blade);
    knife.start_vertex = from;
}

}  // namespace tc
