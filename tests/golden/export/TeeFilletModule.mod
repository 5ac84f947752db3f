MODULE TeeFilletModule
  ! seampath export: 3 weld points; targets are the TCP in wobjTable, tool z = method +x, tool x = method +y
  PERS tooldata tTorch := [TRUE,[[0.0000,12.5000,380.0000],[0.98480775,0.00000000,0.17364818,0.00000000]],[2.5000,[0.0000,0.0000,150.0000],[1,0,0,0],0,0,0]];
  PERS wobjdata wobjTable := [FALSE,TRUE,"",[[800.0000,-200.0000,650.0000],[0.70710678,0.00000000,0.00000000,0.70710678]],[[0,0,0],[1,0,0,0]]];
  CONST speeddata vApproach := [150.0000,500,5000,1000];
  CONST speeddata vWeld := [8.0000,500,5000,1000];
  CONST speeddata vRetreat := [200.0000,500,5000,1000];
  CONST zonedata zTransit := [FALSE,10.0000,15.0000,15.0000,1.5000,15.0000,1.5000];
  CONST zonedata zWeld := [FALSE,1.0000,1.5000,1.5000,0.1500,1.5000,0.1500];
  CONST robtarget pApproach1 := [[164.6447,700.0000,-614.6447],[0.27059805,-0.65328148,0.65328148,-0.27059805],[0,0,0,0],[9E9,9E9,9E9,9E9,9E9,9E9]];
  CONST robtarget pWeld1 := [[200.0000,700.0000,-650.0000],[0.27059805,-0.65328148,0.65328148,-0.27059805],[0,0,0,0],[9E9,9E9,9E9,9E9,9E9,9E9]];
  CONST robtarget pWeld2 := [[200.0000,650.0000,-650.0000],[0.27059805,-0.65328148,0.65328148,-0.27059805],[0,0,0,0],[9E9,9E9,9E9,9E9,9E9,9E9]];
  CONST robtarget pWeld3 := [[200.0000,600.0000,-650.0000],[0.27059805,-0.65328148,0.65328148,-0.27059805],[0,0,0,0],[9E9,9E9,9E9,9E9,9E9,9E9]];
  CONST robtarget pRetreat3 := [[164.6447,600.0000,-614.6447],[0.27059805,-0.65328148,0.65328148,-0.27059805],[0,0,0,0],[9E9,9E9,9E9,9E9,9E9,9E9]];

  PROC TeeFillet()
    ! offline targets carry no arm configuration: let the controller choose it
    ConfJ \Off;
    ConfL \Off;
    MoveJ pApproach1, vApproach, zTransit, tTorch \WObj:=wobjTable;
    ArcLStart pWeld1, vApproach, seamTee, weldTee, fine, tTorch \WObj:=wobjTable;
    ArcL pWeld2, vWeld, seamTee, weldTee, zWeld, tTorch \WObj:=wobjTable;
    ArcLEnd pWeld3, vWeld, seamTee, weldTee, fine, tTorch \WObj:=wobjTable;
    MoveL pRetreat3, vRetreat, fine, tTorch \WObj:=wobjTable;
  ENDPROC
ENDMODULE
