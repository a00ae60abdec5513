#include "als_dds/dds.hpp"

namespace als::dds {

Error::Error(const std::string& what, dds_return_t rc)
    : std::runtime_error(what + ": " + dds_strretcode(rc < 0 ? -rc : rc)), rc_(rc) {}

dds_return_t check(dds_return_t rc, const char* what) {
  if (rc < 0) throw Error(what, rc);
  return rc;
}

void Entity::reset() noexcept {
  if (h_ > 0) dds_delete(h_);
  h_ = 0;
}

Participant::Participant(dds_domainid_t domain_id)
    : Entity(check(dds_create_participant(domain_id, nullptr, nullptr),
                   "create participant (check CYCLONEDDS_URI and the domain id)")) {}

Topic::Topic(const Participant& participant, const dds_topic_descriptor_t* descriptor, const std::string& name,
             const Qos& qos)
    : Entity(check(dds_create_topic(participant.get(), descriptor, name.c_str(), qos.get(), nullptr),
                   ("create topic " + name).c_str())) {}

GuardCondition::GuardCondition(const Participant& participant)
    : Entity(check(dds_create_guardcondition(participant.get()), "create guard condition")) {}

WaitSet::WaitSet(const Participant& participant)
    : Entity(check(dds_create_waitset(participant.get()), "create waitset")) {}

void WaitSet::attach(const Entity& entity, dds_attach_t token) {
  check(dds_waitset_attach(get(), entity.get(), token), "attach to waitset");
}

std::size_t WaitSet::wait(std::int64_t timeout_ns, std::span<dds_attach_t> triggered) {
  const dds_return_t n = dds_waitset_wait(get(), triggered.data(), triggered.size(), timeout_ns < 0 ? 0 : timeout_ns);
  check(n, "wait on waitset");
  return static_cast<std::size_t>(n);
}

}  // namespace als::dds
