#include "human_models/human.h"

#include "common/error.h"

namespace phrisim {

// Minimal ideal human; the imperfections come with the human-models work.
struct Human::Impl {
  HumanSpec spec;
  ControllerGains robot;
};

Human::Human(const HumanSpec& spec, const Game& /*game*/, const ControllerGains& robot,
             double /*dt*/)
    : impl_(std::make_unique<Impl>(Impl{spec, robot})) {}
Human::~Human() = default;
Human::Human(Human&&) noexcept = default;
Human& Human::operator=(Human&&) noexcept = default;

Vec Human::effort(const Vec& z_true) { return nominal(z_true); }
Vec Human::nominal(const Vec& z_true) const { return impl_->robot.u_h(z_true); }
void Human::set_robot_gains(const ControllerGains& robot) { impl_->robot = robot; }
bool Human::is_ideal() const { return true; }
const Mat& Human::law_gain() const { return impl_->robot.K_h; }
const Vec& Human::law_setpoint() const { return impl_->robot.s_h; }

}  // namespace phrisim
