#pragma once
// The CANopen (CiA 301) and drive-profile (CiA 402) subset this project speaks: identifiers
// (predefined connection set), NMT, object indices, controlword / statusword bits, EMCY codes,
// and the PDO mappings used by the master and the motor-node emulator.
//
// PDO mappings (one command and one feedback frame per node per control cycle, as the
// dissertation's 200 Hz command + 200 Hz feedback per node, section 7.2.2):
//   RPDO1 0x200+id, 8 bytes, every SYNC (cyclic synchronous position with offsets): target position
//         i32 counts (0x607A, or 0x60C1.1 in interpolated position mode) | velocity offset i16 in
//         1e-3 rad/s at the joint (0x60B1; the standard's INTEGER32 mapped with its low 16 bits, so
//         that the three fit one frame: +-32.7 rad/s) | torque offset i16 per mille of rated (0x60B2)
//   RPDO2 0x300+id, 2 bytes, event-driven (sent when it changes, and every cycle while the node
//         is not yet enabled or is in Fault): controlword u16 (0x6040). A node acts on it at once.
//   TPDO1 0x180+id, 8 bytes, every SYNC: position actual i32 counts (0x6064) | velocity actual
//         i16 in 1e-3 rad/s at the joint (0x2011) | torque actual i16 per mille of rated (0x6077)
//   TPDO2 0x280+id, 4 bytes, on change (inhibit time): statusword u16 (0x6041) | error code u16 (0x603F)
#include <cstdint>

namespace walk::can::canopen {

// Function codes of the predefined connection set.
constexpr std::uint32_t kNmtId = 0x000;
constexpr std::uint32_t kSyncId = 0x080;
constexpr std::uint32_t kEmcyBase = 0x080;
constexpr std::uint32_t kTpdo1Base = 0x180;
constexpr std::uint32_t kRpdo1Base = 0x200;
constexpr std::uint32_t kTpdo2Base = 0x280;
constexpr std::uint32_t kRpdo2Base = 0x300;
constexpr std::uint32_t kSdoTxBase = 0x580;  // server (node) -> client (master)
constexpr std::uint32_t kSdoRxBase = 0x600;  // client -> server
constexpr std::uint32_t kHeartbeatBase = 0x700;
constexpr int kMaxNodeId = 127;

inline std::uint32_t functionCode(std::uint32_t id) { return id & 0x780u; }
inline int nodeOf(std::uint32_t id) { return static_cast<int>(id & 0x7Fu); }

// NMT commands and states.
enum class NmtCommand : std::uint8_t { Start = 0x01, Stop = 0x02, PreOperational = 0x80, ResetNode = 0x81, ResetCommunication = 0x82 };
enum class NmtState : std::uint8_t { BootUp = 0x00, Stopped = 0x04, Operational = 0x05, PreOperational = 0x7F };

// Objects.
constexpr std::uint16_t kErrorRegister = 0x1001;
constexpr std::uint16_t kProducerHeartbeatTime = 0x1017;  // u16 ms
constexpr std::uint16_t kPidGains = 0x2100;               // sub 1 kp [N m/rad], 2 ki [N m/(rad s)], 3 kd [N m s/rad]: float32
constexpr std::uint16_t kSetEncoder = 0x2020;             // i32 counts: overwrite the encoder (secondary state "set encoder")
constexpr std::uint16_t kHomeSwitchReached = 0x2021;      // u8, read only
constexpr std::uint16_t kErrorCode = 0x603F;
constexpr std::uint16_t kControlword = 0x6040;
constexpr std::uint16_t kStatusword = 0x6041;
constexpr std::uint16_t kModesOfOperation = 0x6060;       // i8
constexpr std::uint16_t kModesOfOperationDisplay = 0x6061;
constexpr std::uint16_t kPositionActual = 0x6064;
constexpr std::uint16_t kFollowingErrorWindow = 0x6065;   // u32 counts
constexpr std::uint16_t kFollowingErrorTimeout = 0x6066;  // u16 ms
constexpr std::uint16_t kMaxTorque = 0x6072;              // u16 per mille of rated torque
constexpr std::uint16_t kTargetPosition = 0x607A;
constexpr std::uint16_t kHomeOffset = 0x607C;             // i32 counts
constexpr std::uint16_t kSoftwarePositionLimit = 0x607D;  // sub 1 min, 2 max: i32 counts
constexpr std::uint16_t kHomingMethod = 0x6098;           // i8
constexpr std::uint16_t kHomingSpeed = 0x6099;            // sub 1: u32 counts/s
constexpr std::uint16_t kInterpolationData = 0x60C1;      // sub 1: i32 counts
constexpr std::uint16_t kInterpolationPeriod = 0x60C2;    // sub 1 u8 units, sub 2 i8 exponent (s)
constexpr std::uint16_t kInterpolationBuffer = 0x60C4;    // sub 2 buffer size (4), sub 3 organisation (0 FIFO), sub 4 position, sub 6 clear
constexpr std::uint16_t kInterpolationSubMode = 0x60C0;    // i16: 0 linear, -2 cubic (the CSP fine interpolation)
constexpr std::uint16_t kVelocityOffset = 0x60B1;          // RPDO1: i16, 1e-3 rad/s at the joint
constexpr std::uint16_t kTorqueOffset = 0x60B2;            // RPDO1: i16, per mille of rated torque

enum class Mode : std::int8_t { ProfilePosition = 1, Homing = 6, InterpolatedPosition = 7, CyclicSyncPosition = 8 };

// Controlword commands (CiA 402 device control) and bits.
constexpr std::uint16_t kCwShutdown = 0x0006;
constexpr std::uint16_t kCwSwitchOn = 0x0007;
constexpr std::uint16_t kCwEnableOperation = 0x000F;
constexpr std::uint16_t kCwDisableVoltage = 0x0000;
constexpr std::uint16_t kCwQuickStop = 0x0002;
constexpr std::uint16_t kCwFaultReset = 0x0080;
constexpr std::uint16_t kCwOperationModeBit4 = 0x0010;  // homing: start; IP: enable interpolation
constexpr std::uint16_t kCwHalt = 0x0100;

// Statusword bits.
constexpr std::uint16_t kSwReadyToSwitchOn = 1u << 0;
constexpr std::uint16_t kSwSwitchedOn = 1u << 1;
constexpr std::uint16_t kSwOperationEnabled = 1u << 2;
constexpr std::uint16_t kSwFault = 1u << 3;
constexpr std::uint16_t kSwVoltageEnabled = 1u << 4;
constexpr std::uint16_t kSwQuickStop = 1u << 5;
constexpr std::uint16_t kSwSwitchOnDisabled = 1u << 6;
constexpr std::uint16_t kSwWarning = 1u << 7;
constexpr std::uint16_t kSwTargetReached = 1u << 10;
constexpr std::uint16_t kSwOperationModeBit12 = 1u << 12;  // homing attained / IP active / CSP target followed
constexpr std::uint16_t kSwOperationModeBit13 = 1u << 13;  // homing error / CSP following error

// CiA 402 power states, read from the statusword.
enum class DriveState { NotReadyToSwitchOn, SwitchOnDisabled, ReadyToSwitchOn, SwitchedOn, OperationEnabled, QuickStopActive, FaultReactionActive, Fault };
DriveState driveState(std::uint16_t statusword);
const char* driveStateName(DriveState s);
// The controlword that moves a drive one step towards OperationEnabled (Fault stays: fault reset
// is the master's decision).
std::uint16_t controlwordTowardsEnabled(DriveState s);

// EMCY error codes (CiA 301 / 402).
constexpr std::uint16_t kEmcyNoError = 0x0000;
constexpr std::uint16_t kEmcyOverCurrent = 0x2310;
constexpr std::uint16_t kEmcyFollowingError = 0x8611;
constexpr std::uint16_t kEmcyHeartbeat = 0x8130;  // life guard / heartbeat error
const char* emcyName(std::uint16_t code);

// Little-endian field access (CANopen byte order).
inline void putU16(std::uint8_t* p, std::uint16_t v) { p[0] = static_cast<std::uint8_t>(v); p[1] = static_cast<std::uint8_t>(v >> 8); }
inline void putU32(std::uint8_t* p, std::uint32_t v) { for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i)); }
inline std::uint16_t getU16(const std::uint8_t* p) { return static_cast<std::uint16_t>(p[0] | (p[1] << 8)); }
inline std::uint32_t getU32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) | (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}

}  // namespace walk::can::canopen
