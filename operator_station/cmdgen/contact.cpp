#include "operator_station/cmdgen/contact.h"

namespace teleprog::cmdgen {

Contact contact_in_base(const world::Contact& c, const Pose& X_BW) {
  Contact b;
  b.f1 = c.f1;
  b.f2 = c.f2;
  b.type = c.type;
  b.p_B = X_BW * c.p_W;
  b.n_B = X_BW.linear() * c.n_W;
  b.e_B = X_BW.linear() * c.e_W;
  return b;
}

}  // namespace teleprog::cmdgen
