//! The proofs of `proofs/`, in the API docs: one module per file, the text included as written
//! (documentation only, no code). Each file states its claims, the items they are about and the
//! tests that check them; a step marked ◇ is measured, not proved.

#[doc = include_str!("../proofs/ERRATA.md")]
pub mod errata {}

#[doc = include_str!("../proofs/README.md")]
pub mod index {}

#[doc = include_str!("../proofs/circle-map.md")]
#[doc = "\n## The items of this proof\n\n- [`circle::eval`](crate::circle::eval)\n"]
pub mod circle_map {}

#[doc = include_str!("../proofs/cli.md")]
#[doc = "\n## The items of this proof\n\n- [`Scenario::from_toml`](crate::scenario::Scenario::from_toml)\n- [`Scenario::validate`](crate::scenario::Scenario::validate)\n- [`sim::check_step`](crate::sim::check_step)\n- [`ScenarioError::Derived`](crate::scenario::ScenarioError::Derived)\n- [`Scenario::run`](crate::scenario::Scenario::run)\n- [`ScenarioError::AccelerationNeedsSampled`](crate::scenario::ScenarioError::AccelerationNeedsSampled)\n"]
pub mod cli {}

#[doc = include_str!("../proofs/closed-loop.md")]
#[doc = "\n## The items of this proof\n\n- [`law::point_command`](crate::law::point_command)\n- [`Gains::new`](crate::law::Gains::new)\n- [`circle::eval`](crate::circle::eval)\n"]
pub mod closed_loop {}

#[doc = include_str!("../proofs/convergence.md")]
#[doc = "\n## The items of this proof\n\n- [`PointLaw::paper_controller`](crate::law::PointLaw::paper_controller)\n- [`PointLaw::raw_command`](crate::law::PointLaw::raw_command)\n- [`circle::eval`](crate::circle::eval)\n- [`sequencer::Config`](crate::sequencer::Config)\n- [`Frame::error`](crate::frame::Frame::error)\n- [`Pose::advance`](crate::pose::Pose::advance)\n- [`Sequencer::step`](crate::sequencer::Sequencer::step)\n"]
pub mod convergence {}

#[doc = include_str!("../proofs/coordinates.md")]
#[doc = "\n## The items of this proof\n\n- [`Frame::error`](crate::frame::Frame::error)\n- [`law::arrival_floor`](crate::law::arrival_floor)\n- [`Sequencer::arrival_distance`](crate::sequencer::Sequencer::arrival_distance)\n- [`sim::local_origin`](crate::sim::local_origin)\n- [`sim::run_path`](crate::sim::run_path)\n- [`sim::run_point`](crate::sim::run_point)\n"]
pub mod coordinates {}

#[doc = include_str!("../proofs/ffi.md")]
pub mod ffi {}

#[doc = include_str!("../proofs/fit.md")]
#[doc = "\n## The items of this proof\n\n- [`Planner::fit`](crate::route::Planner::fit)\n- [`Planner::with_lateral_accel`](crate::route::Planner::with_lateral_accel)\n- [`Fit::with_tolerance`](crate::route::Fit::with_tolerance)\n- [`Fit::with_heading_tolerance`](crate::route::Fit::with_heading_tolerance)\n- [`FitReport::cusps`](crate::route::FitReport::cusps)\n"]
pub mod fit {}

#[doc = include_str!("../proofs/interop.md")]
pub mod interop {}

#[doc = include_str!("../proofs/kinematics.md")]
#[doc = "\n## The items of this proof\n\n- [`pose::wrap_angle`](crate::pose::wrap_angle)\n- [`Pose::advance`](crate::pose::Pose::advance)\n- [`frame::error_frame`](crate::frame::error_frame)\n- [`frame::from_error_frame`](crate::frame::from_error_frame)\n- [`ErrorPose::rate`](crate::frame::ErrorPose::rate)\n"]
pub mod kinematics {}

#[doc = include_str!("../proofs/layers.md")]
pub mod layers {}

#[doc = include_str!("../proofs/limits.md")]
#[doc = "\n## The items of this proof\n\n- [`Limits::scale`](crate::limits::Limits::scale)\n- [`Limits::limit_velocity`](crate::limits::Limits::limit_velocity)\n- [`PointLaw::with_limits`](crate::law::PointLaw::with_limits)\n- [`Sequencer::with_limits`](crate::sequencer::Sequencer::with_limits)\n- [`Sequencer::clock`](crate::sequencer::Sequencer::clock)\n- [`sim`](crate::sim)\n- [`Limits::apply`](crate::limits::Limits::apply)\n- [`Limits::heading_gain`](crate::limits::Limits::heading_gain)\n- [`Sequencer::step`](crate::sequencer::Sequencer::step)\n"]
pub mod limits {}

#[doc = include_str!("../proofs/mutation.md")]
pub mod mutation {}

#[doc = include_str!("../proofs/noise.md")]
#[doc = "\n## The items of this proof\n\n- [`Scenario::from_toml`](crate::scenario::Scenario::from_toml)\n- [`Sequencer::step`](crate::sequencer::Sequencer::step)\n- [`Phase::Align`](crate::sequencer::Phase::Align)\n- [`sim::run_path`](crate::sim::run_path)\n- [`Noise`](crate::sim::Noise)\n- [`Sequencer::arrived`](crate::sequencer::Sequencer::arrived)\n- [`Sequencer::reengage`](crate::sequencer::Sequencer::reengage)\n- [`law::NEAR_RADII`](crate::law::NEAR_RADII)\n- [`PointLaw::command`](crate::law::PointLaw::command)\n- [`Config::arrival_window`](crate::sequencer::Config::arrival_window)\n- [`Config::for_noise`](crate::sequencer::Config::for_noise)\n- [`Sequencer::arrival_mean`](crate::sequencer::Sequencer::arrival_mean)\n"]
pub mod noise {}

#[doc = include_str!("../proofs/path-following.md")]
#[doc = "\n## The items of this proof\n\n- [`Sequencer::step`](crate::sequencer::Sequencer::step)\n- [`sim::run_path`](crate::sim::run_path)\n- [`Sequencer::crossing_guard`](crate::controller::Hybrid::crossing_guard)\n- [`Profile::Terminal`](crate::path::Profile::Terminal)\n- [`Sequencer::evaluate`](crate::sequencer::Sequencer::evaluate)\n- [`sim::SwitchRecord`](crate::sim::SwitchRecord)\n- [`Frame::error`](crate::frame::Frame::error)\n- [`Switch::Crossed`](crate::sequencer::Switch::Crossed)\n"]
pub mod path_following {}

#[doc = include_str!("../proofs/performance.md")]
#[doc = "\n## The items of this proof\n\n- [`circle::eval`](crate::circle::eval)\n- [`PointLaw::command`](crate::law::PointLaw::command)\n- [`Sequencer::step`](crate::sequencer::Sequencer::step)\n- [`literal::point_law`](crate::literal::point_law)\n"]
pub mod performance {}

#[doc = include_str!("../proofs/plot.md")]
#[doc = "\n## The items of this proof\n\n- [`plot::path_svg`](crate::plot::path_svg)\n- [`plot::commands_svg`](crate::plot::commands_svg)\n- [`plot::downsample`](crate::plot::downsample)\n- [`plot::commands_svg_with_limits`](crate::plot::commands_svg_with_limits)\n"]
pub mod plot {}

#[doc = include_str!("../proofs/point-arrival.md")]
#[doc = "\n## The items of this proof\n\n- [`PointLaw::raw_command`](crate::law::PointLaw::raw_command)\n- [`PointLaw::command`](crate::law::PointLaw::command)\n- [`PointLaw::new`](crate::law::PointLaw::new)\n- [`law::arrival_floor`](crate::law::arrival_floor)\n"]
pub mod point_arrival {}

#[doc = include_str!("../proofs/profiles.md")]
#[doc = "\n## The items of this proof\n\n- [`Sequencer::step`](crate::sequencer::Sequencer::step)\n- [`Sequencer::guard`](crate::controller::Hybrid::guard)\n- [`Sequencer::evaluate`](crate::sequencer::Sequencer::evaluate)\n- [`Config::paper`](crate::sequencer::Config::paper)\n"]
pub mod profiles {}

#[doc = include_str!("../proofs/pursuit.md")]
#[doc = "\n## The items of this proof\n\n- [`PurePursuit::new`](crate::pursuit::PurePursuit::new)\n- [`PursuitError`](crate::pursuit::PursuitError)\n- [`PurePursuit::with_limits`](crate::pursuit::PurePursuit::with_limits)\n- [`pursuit::compare::figures`](crate::pursuit::compare::figures)\n- [`compare::compare`](crate::pursuit::compare::compare)\n- [`compare::table`](crate::pursuit::compare::table)\n- [`compare::readme_cases`](crate::pursuit::compare::readme_cases)\n"]
pub mod pursuit {}

#[doc = include_str!("../proofs/python.md")]
#[doc = "\n## The items of this proof\n\n- [`Summary::of`](crate::scenario::Summary::of)\n- [`Summary::to_json`](crate::scenario::Summary::to_json)\n- [`robustness::Merger`](crate::robustness::Merger)\n- [`robustness::read_cells_header`](crate::robustness::read_cells_header)\n- [`MergeError::message`](crate::robustness::MergeError::message)\n- [`Sequencer::step`](crate::sequencer::Sequencer::step)\n"]
pub mod python {}

#[doc = include_str!("../proofs/robustness.md")]
#[doc = "\n## The items of this proof\n\n- [`robustness::Study::run`](crate::robustness::Study::run)\n- [`robustness::lag_factors`](crate::robustness::lag_factors)\n- [`robustness::run_seed`](crate::robustness::run_seed)\n- [`robustness::run_sweep`](crate::robustness::run_sweep)\n- [`robustness::parse_runs_csv`](crate::robustness::parse_runs_csv)\n- [`Percentiles::of`](crate::robustness::Percentiles::of)\n- [`sweep::Sweep`](crate::sweep::Sweep)\n- [`robustness::LegArc::distance`](crate::robustness::LegArc::distance)\n- [`robustness::delay_margin`](crate::robustness::delay_margin)\n- [`Gains::h_max`](crate::law::Gains::h_max)\n"]
pub mod robustness {}

#[doc = include_str!("../proofs/route.md")]
#[doc = "\n## The items of this proof\n\n- [`Route::path`](crate::route::Route::path)\n- [`Planner::dubins`](crate::route::Planner::dubins)\n- [`Route::stations`](crate::route::Route::stations)\n- [`Segment::pose_at`](crate::route::Segment::pose_at)\n- [`Route::segments`](crate::route::Route::segments)\n- [`Planner::reeds_shepp`](crate::route::Planner::reeds_shepp)\n- [`sim::run_path`](crate::sim::run_path)\n- [`RouteError`](crate::route::RouteError)\n"]
pub mod route {}

#[doc = include_str!("../proofs/sequencer.md")]
#[doc = "\n## The items of this proof\n\n- [`sequencer::cubic`](crate::sequencer::cubic)\n- [`Path::leg`](crate::path::Path::leg)\n- [`Profile::Terminal`](crate::path::Profile::Terminal)\n- [`Profile::Approach`](crate::path::Profile::Approach)\n- [`Profile::TerminalFromRest`](crate::path::Profile::TerminalFromRest)\n- [`Sequencer::step`](crate::sequencer::Sequencer::step)\n- [`Phase::Align`](crate::sequencer::Phase::Align)\n- [`Switch`](crate::sequencer::Switch)\n- [`Sequencer::evaluate`](crate::sequencer::Sequencer::evaluate)\n"]
pub mod sequencer {}

#[doc = include_str!("../proofs/simulator.md")]
#[doc = "\n## The items of this proof\n\n- [`sim::run_path`](crate::sim::run_path)\n- [`Sequencer::command_at`](crate::controller::Hybrid::command_at)\n- [`sim::run_point`](crate::sim::run_point)\n- [`Sequencer::guard`](crate::controller::Hybrid::guard)\n- [`Sequencer::crossing_guard`](crate::controller::Hybrid::crossing_guard)\n- [`sim::Noise`](crate::sim::Noise)\n- [`Settings`](crate::sim::Settings)\n- [`Scenario::validate`](crate::scenario::Scenario::validate)\n- [`Scenario::run`](crate::scenario::Scenario::run)\n- [`Scenario::within_bounds`](crate::scenario::Scenario::within_bounds)\n- [`Scenario::warnings`](crate::scenario::Scenario::warnings)\n"]
pub mod simulator {}

#[doc = include_str!("../proofs/singular-sets.md")]
#[doc = "\n## The items of this proof\n\n- [`circle::eval`](crate::circle::eval)\n- [`law::point_command`](crate::law::point_command)\n"]
pub mod singular_sets {}

#[doc = include_str!("../proofs/storage.md")]
#[doc = "\n## The items of this proof\n\n- [`PathBase`](crate::path::PathBase)\n- [`Path`](crate::path::Path)\n- [`OwnedPath`](crate::path::OwnedPath)\n- [`SequencerBase`](crate::sequencer::SequencerBase)\n- [`Sequencer`](crate::sequencer::Sequencer)\n- [`OwnedSequencer`](crate::sequencer::OwnedSequencer)\n- [`SequencerBase::new`](crate::sequencer::SequencerBase::new)\n- [`PathBase::gains`](crate::path::PathBase::gains)\n"]
pub mod storage {}

#[doc = include_str!("../proofs/view.md")]
#[doc = "\n## The items of this proof\n\n- [`plot::downsample`](crate::plot::downsample)\n- [`sim::measured_poses`](crate::sim::measured_poses)\n- [`sim::Measurement`](crate::sim::Measurement)\n"]
pub mod view {}
