// CiA 402 power states from the statusword (CiA 402 table "state coding") and EMCY names.
#include "walk/can/canopen.hpp"

namespace walk::can::canopen {

DriveState driveState(std::uint16_t sw) {
  if ((sw & 0x4F) == 0x00) return DriveState::NotReadyToSwitchOn;
  if ((sw & 0x4F) == 0x40) return DriveState::SwitchOnDisabled;
  if ((sw & 0x6F) == 0x21) return DriveState::ReadyToSwitchOn;
  if ((sw & 0x6F) == 0x23) return DriveState::SwitchedOn;
  if ((sw & 0x6F) == 0x27) return DriveState::OperationEnabled;
  if ((sw & 0x6F) == 0x07) return DriveState::QuickStopActive;
  if ((sw & 0x4F) == 0x0F) return DriveState::FaultReactionActive;
  if ((sw & 0x4F) == 0x08) return DriveState::Fault;
  return DriveState::NotReadyToSwitchOn;
}

const char* driveStateName(DriveState s) {
  switch (s) {
    case DriveState::NotReadyToSwitchOn: return "not ready to switch on";
    case DriveState::SwitchOnDisabled: return "switch on disabled";
    case DriveState::ReadyToSwitchOn: return "ready to switch on";
    case DriveState::SwitchedOn: return "switched on";
    case DriveState::OperationEnabled: return "operation enabled";
    case DriveState::QuickStopActive: return "quick stop active";
    case DriveState::FaultReactionActive: return "fault reaction active";
    case DriveState::Fault: return "fault";
  }
  return "?";
}

std::uint16_t controlwordTowardsEnabled(DriveState s) {
  switch (s) {
    case DriveState::SwitchOnDisabled: return kCwShutdown;
    case DriveState::ReadyToSwitchOn: return kCwSwitchOn;
    case DriveState::SwitchedOn:
    case DriveState::OperationEnabled: return kCwEnableOperation;
    case DriveState::QuickStopActive: return kCwDisableVoltage;
    default: return kCwShutdown;
  }
}

const char* emcyName(std::uint16_t code) {
  switch (code) {
    case kEmcyNoError: return "error reset / no error";
    case kEmcyOverCurrent: return "over-current";
    case kEmcyFollowingError: return "following error";
    case kEmcyHeartbeat: return "heartbeat error";
    default: return "device-specific error";
  }
}

}  // namespace walk::can::canopen
