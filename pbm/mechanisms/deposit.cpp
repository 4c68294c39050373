#include "pbm/mechanisms/deposit.hpp"

namespace hsgsim::pbm {

void deposit(const Grid& g, const Layout& L, int ic, int jc, int k, double number, double solid, double liquid,
             double* dydt) {
  if (number <= 0.0) return;
  const Split s = cell_average_split(g, ic, jc, solid / number, liquid / number);
  // the weights beyond the grid take the mass of their own (virtual) pivots, so the
  // outside accumulators only ever receive sums of products >= 0 (a remainder computed as
  // a difference would be negative by round-off half the time)
  double out_n = 0.0, out_x = 0.0, out_y = 0.0;
  bool inside = false;
  for (int a = 0; a < 2; ++a) {
    if (s.wi[a] == 0.0) continue;
    for (int b = 0; b < 2; ++b) {
      if (s.wj[b] == 0.0) continue;
      const double n = number * s.wi[a] * s.wj[b];
      if (s.i[a] < g.ns() && s.j[b] < g.nl()) {
        dydt[L.n(g.cell(s.i[a], s.j[b]), k)] += n;
        inside = true;
        continue;
      }
      out_n += n;
      out_x += n * (s.i[a] < g.ns() ? g.solid().pivot(s.i[a]) : g.solid().virtual_pivot());
      out_y += n * (s.j[b] < g.nl() ? g.liquid().pivot(s.j[b]) : g.liquid().virtual_pivot());
    }
  }
  if (!inside) {  // all of it lies beyond the grid: exactly what came
    out_n = number;
    out_x = solid;
    out_y = liquid;
  } else if (const double kept = s.wi[0] + s.wi[1]; kept < 1.0) {
    out_n += number * (1.0 - kept);  // below the first solid pivot: fewer granules carry the mass
  }
  if (out_n > 0.0) {
    dydt[L.out(k, kOutNumber)] += out_n;
    dydt[L.out(k, kOutSolid)] += out_x;
    dydt[L.out(k, kOutLiquid)] += out_y;
  }
}

}  // namespace hsgsim::pbm
