// The ground truth's same-foot bounces in ../shared/datasets/steps/ (Oxford Step Counter DataSet,
// CC BY 4.0, see tests/steps.test.js): a step is every 0→1 transition of either foot switch, and a
// bounce is one that comes less than 0.4 s after the same foot's previous one (a foot's own steps
// are a stride apart; these are the switch losing contact for a sample or two, 0.18-0.39 s).
// The converted logs do not say which foot a step was, so these were counted by reading the data
// set's own optimisation/data/<file>/stepcounter.csv (timestamp ns, right, left; not in ../shared),
// every file's step total checked against its `true_steps`. The same count, as a one-liner:
//   awk -F, 'NR>1{for(f=2;f<=3;f++)if($f==1&&p[f]==0){n++;if(f in last&&$1-last[f]<4e8)b++;
//     last[f]=$1}}{p[2]=$2;p[3]=$3}END{print n+0, b+0}' stepcounter.csv     (steps, bounces)
// Files of the data set not listed have none. For judging the detector's errors only
// (docs/STEPS.md); scores use the truth as it is.

const BOUNCES = {
  Pixel_Jamie_Hard_Armband_1: 11,
  Pixel_Jamie_Hard_Armband_2: 11,
  Pixel_Jamie_Hard_BackPocket_2: 1,
  Pixel_Jamie_Hard_FrontPocket_2: 1,
  Pixel_Jamie_Hard_InHand_4: 1,
  Pixel_Jamie_Hard_NeckPouch_2: 1,
  Pixel_Jamie_Hard_SwingingArm_1: 19,
  Pixel_Jamie_Hard_SwingingArm_2: 15,
  Samsung_Carmelo_Hard_FrontPocket_1: 1,
  Samsung_Carmelo_Hard_FrontPocket_2: 3,
  Samsung_Carmelo_Hard_InHand_1: 3,
  Samsung_Carmelo_Hard_InHand_2: 1,
  Samsung_Dario_Hard_ArmBand_1: 4,
  Samsung_Dario_Hard_ArmBand_2: 13,
  Samsung_Dario_Hard_FrontPocket_1: 6,
  Samsung_Dario_Hard_FrontPocket_2: 5,
  Samsung_Dario_Hard_InHand_2: 1,
  Samsung_Dario_Hard_NeckPouch_2: 1,
  Samsung_Jamie_Hard_InHand_1: 4,
};

/**
 * Same-foot bounces in the truth of a step log with header `header`: a count for the data set's
 * optimisation recordings (named in the header's `source`; all 48 were counted), null for others.
 */
export function truthBounces(header) {
  const name = /Oxford Step Counter DataSet, optimisation\/data\/(\S+)/.exec(header?.source ?? "")?.[1];
  return name ? (BOUNCES[name] ?? 0) : null;
}
