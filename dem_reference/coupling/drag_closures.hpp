// The drag on a particle in a gas (thesis section 2.4): F_drag = 6 pi mu R (u - v) F(Re, eps)
// (eq. 2.8), u the interstitial gas velocity, Re = 2 R rho eps |u - v| / mu, and F one of
//   stokes            F = 1 (a lone sphere at Re -> 0)
//   schiller-naumann  F = 1 + 0.15 Re^0.687 (a lone sphere, Re up to ~800; eq. 2.9's dilute
//                     branch at eps = 1)
//   ergun-wen-yu      eq. 2.9: Wen & Yu above eps = 0.8, Ergun below
//   beetstra          eq. 2.10 (Beetstra, van der Hoef & Kuipers 2007, monodisperse)
// Both bed closures are eps F_B, F_B the drag normalised by the Stokes drag on the superficial slip
// velocity (docs/design.md section 8.5, docs/gas.md), so with the momentum equation's -eps grad p a
// fixed bed obeys Ergun's equation exactly under ergun-wen-yu below eps = 0.8.
#pragma once

#include <string>

namespace nvs::dem::coupling {

enum class DragClosure { stokes, schiller_naumann, ergun_wen_yu, beetstra };

// InputError naming `name` and the closures there are.
DragClosure drag_closure_named(const std::string& name);
std::string closure_name(DragClosure c);

// F(Re, eps) of eq. 2.8 (dimensionless), for Re >= 0 and eps in (0, 1].
double drag_factor(DragClosure c, double reynolds, double porosity);

}  // namespace nvs::dem::coupling
