<?xml version="1.0" encoding="UTF-8"?>
<SeampathProgram version="1" name="TeeFillet" module="TeeFilletModule" units="mm" quaternionOrder="w x y z">
  <Tool name="tTorch" massKg="2.5000">
    <Tcp x="0.0000" y="12.5000" z="380.0000" q1="0.98480775" q2="0.00000000" q3="0.17364818" q4="0.00000000"/>
    <CentreOfGravity x="0.0000" y="0.0000" z="150.0000"/>
  </Tool>
  <WorkObject name="wobjTable">
    <Frame x="800.0000" y="-200.0000" z="650.0000" q1="0.70710678" q2="0.00000000" q3="0.00000000" q4="0.70710678"/>
  </WorkObject>
  <ToolAxes x="+y" z="+x"/>
  <Speeds approach="150.0000" weld="8.0000" retreat="200.0000"/>
  <Targets>
    <Target order="1" name="pApproach1" role="approach" controlPoint="1" x="164.6447" y="700.0000" z="-614.6447" q1="0.27059805" q2="-0.65328148" q3="0.65328148" q4="-0.27059805"/>
    <Target order="2" name="pWeld1" role="weld" controlPoint="1" x="200.0000" y="700.0000" z="-650.0000" q1="0.27059805" q2="-0.65328148" q3="0.65328148" q4="-0.27059805"/>
    <Target order="3" name="pRetreat1" role="retreat" controlPoint="1" x="164.6447" y="700.0000" z="-614.6447" q1="0.27059805" q2="-0.65328148" q3="0.65328148" q4="-0.27059805"/>
    <Target order="4" name="pApproach2" role="approach" controlPoint="2" x="164.6447" y="650.0000" z="-614.6447" q1="0.27059805" q2="-0.65328148" q3="0.65328148" q4="-0.27059805"/>
    <Target order="5" name="pWeld2" role="weld" controlPoint="2" x="200.0000" y="650.0000" z="-650.0000" q1="0.27059805" q2="-0.65328148" q3="0.65328148" q4="-0.27059805"/>
    <Target order="6" name="pRetreat2" role="retreat" controlPoint="2" x="164.6447" y="650.0000" z="-614.6447" q1="0.27059805" q2="-0.65328148" q3="0.65328148" q4="-0.27059805"/>
    <Target order="7" name="pApproach3" role="approach" controlPoint="3" x="164.6447" y="600.0000" z="-614.6447" q1="0.27059805" q2="-0.65328148" q3="0.65328148" q4="-0.27059805"/>
    <Target order="8" name="pWeld3" role="weld" controlPoint="3" x="200.0000" y="600.0000" z="-650.0000" q1="0.27059805" q2="-0.65328148" q3="0.65328148" q4="-0.27059805"/>
    <Target order="9" name="pRetreat3" role="retreat" controlPoint="3" x="164.6447" y="600.0000" z="-614.6447" q1="0.27059805" q2="-0.65328148" q3="0.65328148" q4="-0.27059805"/>
  </Targets>
  <Moves>
    <Move order="1" target="pApproach1" type="joint" speed="approach" zone="transit" arc="none"/>
    <Move order="2" target="pWeld1" type="linear" speed="approach" zone="fine" arc="start"/>
    <Move order="3" target="pWeld2" type="linear" speed="weld" zone="weld" arc="on"/>
    <Move order="4" target="pWeld3" type="linear" speed="weld" zone="fine" arc="end"/>
    <Move order="5" target="pRetreat3" type="linear" speed="retreat" zone="fine" arc="none"/>
  </Moves>
</SeampathProgram>
