#include "pbm/mechanisms/deposit.hpp"

namespace hsgsim::pbm {

void deposit(const Grid& g, const Layout& L, int ic, int jc, int k, double number, double solid, double liquid,
             double* dydt) {
  if (number <= 0.0) return;
  const Split s = cell_average_split(g, ic, jc, solid / number, liquid / number);
  double in_n = 0.0, in_x = 0.0, in_y = 0.0;
  for (int a = 0; a < 2; ++a) {
    if (s.wi[a] == 0.0 || s.i[a] >= g.ns()) continue;
    for (int b = 0; b < 2; ++b) {
      if (s.wj[b] == 0.0 || s.j[b] >= g.nl()) continue;
      const double n = number * s.wi[a] * s.wj[b];
      const int c = g.cell(s.i[a], s.j[b]);
      dydt[L.n(c, k)] += n;
      in_n += n;
      in_x += n * g.xs(c);
      in_y += n * g.yl(c);
    }
  }
  if (in_n < number) {  // part of the split lies beyond the last section
    dydt[L.out(k, kOutNumber)] += number - in_n;
    dydt[L.out(k, kOutSolid)] += solid - in_x;
    dydt[L.out(k, kOutLiquid)] += liquid - in_y;
  }
}

}  // namespace hsgsim::pbm
